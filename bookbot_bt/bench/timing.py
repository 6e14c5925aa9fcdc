"""The pick time, charged honestly from the world's timeline.

The simulated clock sees the robot move but not the computer think: a capture is
instantaneous and perception or planning cost no clock time. So the pick time is the clock
time from the base's first arrival at the target's shelf to the carry's start (the first
base motion with the target held), plus, for every camera frame captured and every arm
trajectory started in that window, a stated fixed cost (the suite's ``time`` section: by
default 1 s a frame, the order of the paper's image processing, section 2.4, and 0.2 s a
plan, above the planner's measured 0.14 s). Skills that hold the clock for their own
work's measured cost (``/work/charged_s`` on the blackboard) already have that on the
clock; the stated costs are charged less it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from bookbot_bt.bench.suite import TimeCharge
from bookbot_bt.bench.targets import CatalogueEntry

#: The base is "at the shelf" when it stops within this of the shelf's front (shelf x), m.
AT_SHELF_M = 1.5


@dataclass(frozen=True)
class PickTime:
    """A pick's time: the clock's, what is charged besides, and the counts charged for."""

    clock_s: float | None
    charged_s: float | None
    frames: int
    plans: int


def pick_time(
    world: Any, entry: CatalogueEntry, charge: TimeCharge, on_clock_s: float = 0.0
) -> PickTime:
    """The pick time of a run on ``world`` for the target of ``entry``.

    ``on_clock_s`` is what the robot's skills already held the clock for their own work
    (``/work/charged_s``): the stated costs are charged less that, so nothing is counted
    twice (and never less than the clock shows)."""
    timeline = list(getattr(world, "timeline", ()))
    shelf = world.library.shelf(entry.shelf)
    start = None
    for t, kind, detail in timeline:
        if kind == "base_done" and detail:
            x, y = (float(v) for v in detail.split(","))
            sx, sy = shelf.to_shelf(x, y)
            if -AT_SHELF_M < sx < 0.0 and abs(sy) < shelf.length_m / 2 + 0.5:
                start = t
                break
    if start is None:
        return PickTime(None, None, 0, 0)
    end = next(
        (
            t
            for t, kind, detail in timeline
            if kind == "base_goal" and t >= start and entry.book_id in detail.split(",")
        ),
        None,
    )
    stop = end if end is not None else world.now_s
    frames = sum(1 for t, kind, _ in timeline if kind == "capture" and start <= t <= stop)
    plans = sum(1 for t, kind, _ in timeline if kind == "follow" and start <= t <= stop)
    if end is None:
        return PickTime(None, None, frames, plans)
    clock = end - start
    stated = frames * charge.frame_cost_s + plans * charge.plan_cost_s
    charged = clock + max(0.0, stated - on_clock_s)
    return PickTime(round(clock, 3), round(charged, 3), frames, plans)
