"""`fetch_book` on the simulation repeats for a seed however fast the computer is: the
world waits between ticks for the work and frames due (bookbot_bt/lockstep.py), so a run
whose perception and rendering are made slower ends the same, tick for tick."""

from __future__ import annotations

import time
from typing import Any

import pytest

from bookbot_bt.drivers.sim.camera import SimCamera
from bookbot_bt.runner import RunOptions, RunResult, run_tree
from bookbot_bt.skills.support import scan

SEED = 2


def _run() -> RunResult:
    return run_tree("fetch_book", {}, RunOptions(seed=SEED, display="quiet"))


def _same(a: RunResult, b: RunResult) -> None:
    assert (a.outcome, a.ticks, a.clock_s) == (b.outcome, b.ticks, b.clock_s)
    assert a.summary().split(" | ", 1)[1] == b.summary().split(" | ", 1)[1]  # not the wall time
    keys = ("/work/charged_s", "/target/book")
    assert [repr(a.blackboard.get(k)) for k in keys] == [repr(b.blackboard.get(k)) for k in keys]


def test_a_slower_computer_gives_the_same_run(monkeypatch: pytest.MonkeyPatch) -> None:
    quick = _run()
    assert quick.outcome == "SUCCESS"
    locate, render = scan.locate, SimCamera.render_snapshot
    locates = 0

    def slow_locate(*args: Any) -> Any:
        nonlocal locates
        locates += 1
        time.sleep(0.2)  # longer than a look's 0.15 s charge: the world must wait for it
        return locate(*args)

    def slow_render(self: SimCamera, shot: Any) -> Any:
        time.sleep(0.1)  # two ticks of wall time per frame
        return render(self, shot)

    monkeypatch.setattr(scan, "locate", slow_locate)
    monkeypatch.setattr(SimCamera, "render_snapshot", slow_render)
    slow = _run()
    _same(quick, slow)
    # it waited between ticks for each look's extra 0.05 s at least (a bound that a loaded
    # machine only raises; comparing with the quick run's own waits was not: under load
    # the quick run waits too)
    assert locates > 0 and slow.lockstep_s >= 0.05 * locates
    assert slow.tick_stats is not None and slow.tick_stats.max_ms < 100.0  # never a 0.1 s tick
