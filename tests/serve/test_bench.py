"""`bookbot bench serve` on a tiny load: it runs and reports both latency runs."""

from __future__ import annotations

import json

import pytest

from bookbot_bt.cli import main


@pytest.mark.slow
def test_the_load_benchmark_reports_latency_for_one_reader_and_for_many(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["bench", "serve", "--json", "--skip", "delivery", "--readers", "3", "--seconds", "1.5"]
    assert main(argv) == 0
    figures = json.loads(capsys.readouterr().out)
    baseline, loaded = figures["load"]["baseline"], figures["load"]["loaded"]
    assert (baseline["readers"], loaded["readers"]) == (1, 3)
    # How many calls each run makes is a speed figure (the bench's to report, not a unit
    # test's to hold: it flaked on a loaded machine); that both ran without errors is.
    assert loaded["errors"] == 0 and loaded["calls"] > 0 and baseline["calls"] > 0
    ms = loaded["latency_ms"]
    assert 0 < ms["p50"] <= ms["p95"] <= ms["p99"] <= ms["max"]


def test_bad_arguments_are_refused() -> None:
    assert main(["bench", "serve", "--readers", "0"]) == 2
