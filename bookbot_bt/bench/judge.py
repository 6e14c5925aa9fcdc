"""Judging a fetch from the world's truth, never from what the tree believes.

Success is strict: the run ended with the target, and only the target, in the gripper, the
base at the desk, and no book on the floor. Besides, the judge counts what the run did to
the library: wrong books in the hand, stacks, books dropped, books left tipped (lean
changed by more than 5 degrees) or pushed (moved more than 10 mm), books on the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.bench.targets import CatalogueEntry

#: A book moved further than this from where it stood is disturbed, m.
PUSHED_M = 0.010
#: A book whose lean changed by more than this is left tipped, rad.
TIPPED = math.radians(5.0)
#: The base counts as at the desk within this of the map's home pose, m.
AT_DESK_M = 0.3


@dataclass(frozen=True)
class Verdict:
    """What the world shows at the end of a run."""

    success: bool
    target_held: bool
    others_held: tuple[str, ...]
    at_desk: bool
    on_floor: int
    disturbed: int
    target_moved_m: float
    place: str  # a short description of where things ended


def judge(world: Any, entry: CatalogueEntry) -> Verdict:
    """The verdict of the world ``world`` (a SimWorld or one with the same truth)."""
    truth = world.truth()
    held = [book.id for book in truth.in_gripper]
    target = truth.books.get(entry.book_id)
    others = tuple(b for b in held if b != entry.book_id)
    home = world.library.home
    at_desk = math.hypot(truth.base_pose.x - home.x, truth.base_pose.y - home.y) <= AT_DESK_M
    on_floor = len(truth.on_floor)
    disturbed = 0
    for book in truth.books.values():
        if book.id == entry.book_id:
            continue
        if book.place != "shelf":
            disturbed += 1
            continue
        initial = world.initial[book.id]
        moved = float(np.linalg.norm(book.T_shelf_book[:3, 3] - initial[:3, 3]))
        lean0 = math.atan2(float(initial[1, 2]), float(initial[2, 2]))
        if moved > PUSHED_M or abs(book.lean - lean0) > TIPPED:
            disturbed += 1
    target_held = entry.book_id in held
    success = target_held and not others and at_desk and on_floor == 0
    if on_floor:
        place = "book on the floor"
    elif others and target_held:
        place = "stack in the gripper"
    elif others:
        place = "wrong book in the gripper"
    elif target_held:
        place = "target in the gripper" + ("" if at_desk else ", not at the desk")
    elif target is not None and target.displacement_m > 0.001:
        place = "target pushed, on the shelf"
    else:
        place = "target on the shelf"
    return Verdict(
        success=success,
        target_held=target_held,
        others_held=others,
        at_desk=at_desk,
        on_floor=on_floor,
        disturbed=disturbed,
        target_moved_m=float(target.displacement_m) if target is not None else 0.0,
        place=place,
    )
