"""Every numeric option refuses nan, inf and out-of-range values (exit 2, naming it), and a
--realtime run that falls behind its rate says so once."""

from __future__ import annotations

import dataclasses
import io
import logging
import math
import time
from pathlib import Path

import pytest

from bookbot_bt.cli import main
from bookbot_bt.clock import SimClock
from bookbot_bt.errors import BookbotError
from bookbot_bt.runner import EXIT_SUCCESS, RunOptions, run_tree
from tests.skills.stubs import stub_drivers

BAD_NUMBERS = ["nan", "inf", "-inf", "1e308", "-1", "0", "abc"]


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["run", "demo", "--rate"], "--rate"),
        (["run", "demo", "--timeout"], "--timeout"),
        (["sim", "render", "-o", "out", "--y-m"], "--y-m"),
        (["calibrate", "camera", "x.png", "-o", "s.yaml", "--square-mm"], "--square-mm"),
        (["calibrate", "laser", "x.png", "--sensor", "s.yaml", "--distance-mm"], "--distance-mm"),
    ],
)
def test_non_finite_and_out_of_range_numbers_exit_2(
    argv: list[str], option: str, capsys: pytest.CaptureFixture[str]
) -> None:
    for bad in BAD_NUMBERS:
        if option == "--y-m" and bad in ("-1", "0"):
            continue  # a position may be zero or negative
        start = time.monotonic()
        assert main([*argv, bad]) == 2, (option, bad)
        assert option in capsys.readouterr().err
        assert time.monotonic() - start < 5  # refused at once, never a hang


@pytest.mark.parametrize(
    ("option", "bad"), [("--seed", "-1"), ("--seed", "2e9x"), ("--seed", "99999999999")]
)
def test_integer_options_are_checked_too(
    option: str, bad: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", "demo", option, bad]) == 2
    assert option in capsys.readouterr().err


@pytest.mark.parametrize("rate_hz", [math.nan, math.inf, 0.0, -5.0, 1e308])
def test_the_api_refuses_the_same_rates(rate_hz: float) -> None:
    with pytest.raises(BookbotError, match="rate"):
        run_tree("demo", {}, RunOptions(rate_hz=rate_hz, display="quiet", stream=io.StringIO()))


@pytest.mark.parametrize("timeout_s", [math.nan, math.inf, -1.0, 0.0])
def test_the_api_refuses_the_same_timeouts(timeout_s: float) -> None:
    with pytest.raises(BookbotError, match="timeout"):
        options = RunOptions(timeout_s=timeout_s, display="quiet", stream=io.StringIO())
        run_tree("demo", {}, options)


class SlowWorld:
    """A simulation step that takes 4 ms of wall time: 1000 Hz cannot be kept."""

    def step_to(self, now_s: float) -> None:
        time.sleep(0.004)


def test_a_realtime_run_that_falls_behind_warns_once(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    tree = tmp_path / "wait.yaml"
    tree.write_text("tree: wait\nroot: {wait: {seconds: 0.4}}\n")
    clock = SimClock()
    drivers = dataclasses.replace(stub_drivers(clock), world=SlowWorld())
    options = RunOptions(
        drivers=drivers,
        clock=clock,
        rate_hz=1000,
        realtime=True,
        display="quiet",
        stream=io.StringIO(),
    )
    with caplog.at_level(logging.WARNING, logger="bookbot.runner"):
        result = run_tree(str(tree), {}, options)
    assert result.exit_code == EXIT_SUCCESS
    warnings = [r.getMessage() for r in caplog.records if "falling behind" in r.getMessage()]
    assert len(warnings) == 1, warnings
    assert "1000 Hz" in warnings[0]


def test_a_realtime_run_that_keeps_up_does_not_warn(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    tree = tmp_path / "wait.yaml"
    tree.write_text("tree: wait\nroot: {wait: {seconds: 0.3}}\n")
    options = RunOptions(rate_hz=20, realtime=True, display="quiet", stream=io.StringIO())
    with caplog.at_level(logging.WARNING, logger="bookbot.runner"):
        run_tree(str(tree), {}, options)
    assert not [r for r in caplog.records if "falling behind" in r.getMessage()]
