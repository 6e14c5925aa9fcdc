"""`bookbot bench executive` refuses counts it cannot measure with (exit status 2)."""

from __future__ import annotations

import argparse

import pytest

from bookbot_bt.bench.executive import add_arguments


@pytest.mark.parametrize(
    "argv",
    [["--ticks", "0"], ["--repeats", "0"], ["--fetch-runs", "-1"], ["--realtime-runs", "x"]],
)
def test_counts_out_of_range_are_usage_errors(argv: list[str]) -> None:
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    with pytest.raises(SystemExit) as caught:
        parser.parse_args(argv)
    assert caught.value.code == 2


def test_counts_in_range_are_taken() -> None:
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = parser.parse_args(["--fetch-runs", "0", "--realtime-runs", "0", "--ticks", "1"])
    assert (args.fetch_runs, args.realtime_runs, args.ticks, args.repeats) == (0, 0, 1, 5)
