"""The pick time: the clock from the stop at the shelf to the carry, plus frames and plans."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from bookbot_bt.bench.suite import TimeCharge
from bookbot_bt.bench.targets import CatalogueEntry
from bookbot_bt.bench.timing import pick_time
from bookbot_bt.library import LibraryMap


@dataclass
class _World:
    library: LibraryMap
    timeline: list[tuple[float, str, str]] = field(default_factory=list)
    now_s: float = 100.0


def _entry() -> CatalogueEntry:
    return CatalogueEntry("B1-1-03", "B1", 1, 0.1, 0.02, 0.05)


def _stand(library: LibraryMap) -> str:
    pose = library.stand_pose("B1")
    return f"{pose.x:.3f},{pose.y:.3f}"


def test_the_pick_is_charged_for_every_frame_and_plan_in_its_window() -> None:
    library = LibraryMap.load()
    world = _World(library)
    world.timeline = [
        (0.0, "capture", ""),  # before the arrival: not charged
        (1.0, "base_goal", ""),
        (5.0, "base_done", "0.300,0.000"),  # at the desk, not at B1
        (9.0, "base_done", _stand(library)),
        (10.0, "capture", ""),
        (10.5, "capture", ""),
        (11.0, "follow", ""),
        (12.0, "follow", ""),
        (13.0, "base_goal", "B1-1-04"),  # moving with another book: not the carry
        (15.0, "base_done", _stand(library)),
        (20.0, "base_goal", "B1-1-03"),  # the carry
        (21.0, "capture", ""),
    ]
    timing = pick_time(world, _entry(), TimeCharge(frame_cost_s=1.0, plan_cost_s=0.2))
    assert timing.clock_s == pytest.approx(11.0)
    assert (timing.frames, timing.plans) == (2, 2)
    assert timing.charged_s == pytest.approx(11.0 + 2 * 1.0 + 2 * 0.2)


def test_no_carry_no_pick_time() -> None:
    library = LibraryMap.load()
    world = _World(library, [(9.0, "base_done", _stand(library)), (10.0, "capture", "")])
    timing = pick_time(world, _entry(), TimeCharge())
    assert timing.charged_s is None and timing.frames == 1
    assert pick_time(_World(library), _entry(), TimeCharge()).clock_s is None


def test_what_the_skills_charged_on_the_clock_is_not_charged_twice() -> None:
    library = LibraryMap.load()
    world = _World(library)
    world.timeline = [
        (9.0, "base_done", _stand(library)),
        (10.0, "capture", ""),
        (10.5, "capture", ""),
        (20.0, "base_goal", "B1-1-03"),
    ]
    charge = TimeCharge(frame_cost_s=1.0, plan_cost_s=0.2)
    assert pick_time(world, _entry(), charge, on_clock_s=0.5).charged_s == pytest.approx(12.5)
    assert pick_time(world, _entry(), charge, on_clock_s=5.0).charged_s == pytest.approx(11.0)
