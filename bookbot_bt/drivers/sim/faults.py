"""Faults a benchmark injects to measure verification (``sim.fault: {kind, book}``).

Each fires at most once, on the first grasp that holds the named book:

- **stack**: the neighbour the book touches (the one across the narrower seam, among
  those that stood within ``STACK_SEAM_M`` of it at the start and whose spine is within
  ``STACK_DEPTH_M`` of the book's now) comes out with it, stuck to its cover: two books
  leave the board, the fingers squeeze only the target, so the width the gripper reads is
  the target's and only the gap left or a look at the hand tells. A book that did not
  touch the target's cover, or that a finger pushed far back into the shelf (its cover
  slid along the target's), is not stuck to it; with no such neighbour the fault does not
  fire. (The seam is the one where they stood: the finger plate that enters between two
  touching books pushes the neighbour aside, but only over the plate's 30 mm of a cover.)
- **neighbour**: the fingers hold a neighbour instead: the two swap places in the row
  (the span they fill stays), as if the hand had come down one book aside. The width and
  the gap are the neighbour's.
- **drop**: the held books slip out once they are 5 cm clear of the board's front edge,
  on their way out.

Nothing a skill can read says that a fault fired; the world logs it for the judge.
The physics world fires the same faults by its own means
(`bookbot_bt.drivers.sim.physics.faults`), with `neighbours`, `swap` and `fire` from here.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Protocol

import numpy as np

from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, extent_at, section
from bookbot_bt.library import LibraryMap, Shelf

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld


class FaultWorld(Protocol):
    """What the faults need of a world (the geometric one or the physics one)."""

    library: LibraryMap
    boards: dict[tuple[str, int], list[SimBook]]
    fault: tuple[str, str] | None
    fault_fired: str
    now_s: float

    def set_pose(self, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None: ...

    def log(self, t: float, text: str) -> None: ...

    def mark(self, kind: str, detail: str = "") -> None: ...


#: A dropped-in-carry fault fires this far in front of the board's front edge, m.
DROP_CLEAR_M = 0.05
#: A stacked neighbour touched the book where they stood: their seam at the start was at
#: most this, m (a book across a wider gap is not stuck to the cover).
STACK_SEAM_M = 0.002
#: ... and stands beside it: their spines at most this far apart in depth, m (a book a
#: finger pushed back into the shelf slid along the cover; the generated rows spread their
#: spines over 10 mm).
STACK_DEPTH_M = 0.02
#: Heights at which the seams between books are measured, m.
_SEAM_LEVELS = np.array([0.01, 0.05, 0.1])


def neighbours(world: FaultWorld, book: SimBook) -> list[tuple[float, SimBook]]:
    """The book's neighbours on its board with the seam to each (m), narrowest first."""
    row = [b for b in world.boards[(book.shelf, book.board)] if b.place is Place.SHELF or b is book]
    row.sort(key=lambda b: -float(b.T_shelf_book[1, 3]))
    if book not in row:
        return []
    i = row.index(book)
    out = []
    for j in (i - 1, i + 1):
        if 0 <= j < len(row):
            out.append((seam_m(book, row[j]), row[j]))
    return sorted(out, key=lambda pair: pair[0])


def stacked(
    book: SimBook, near: list[tuple[float, SimBook]], initial: Mapping[str, FloatArray]
) -> SimBook | None:
    """The neighbour of ``near`` (`neighbours`: seam, book) that a stack fault brings out
    stuck to ``book``: the narrowest seam's among those that touched it where they stood
    (their seam in the ``initial`` poses, shelf frame by book id, at most ``STACK_SEAM_M``;
    the seam now for a book without one) and stand beside it now (spines within
    ``STACK_DEPTH_M``); None when none does."""
    where_stood = sorted(
        (
            (
                _seam_between(book, initial[book.id], other, initial[other.id])
                if book.id in initial and other.id in initial
                else seam
            ),
            i,
            other,
        )
        for i, (seam, other) in enumerate(near)
    )
    for seam, _, other in where_stood:
        if seam <= STACK_SEAM_M and abs(other.spine_x_m - book.spine_x_m) <= STACK_DEPTH_M:
            return other
    return None


def _seam_between(a: SimBook, T_a: FloatArray, b: SimBook, T_b: FloatArray) -> float:
    """`seam_m` of two books at the poses ``T_a`` and ``T_b`` (shelf frame), m."""
    return _seam(section(T_a, a.thickness_m, a.height_m), section(T_b, b.thickness_m, b.height_m))


def seam_m(a: SimBook, b: SimBook) -> float:
    """The narrowest gap between two books' cross-sections near the board, m."""
    return _seam(a.section(), b.section())


def _seam(section_a: FloatArray, section_b: FloatArray) -> float:
    """The narrowest gap between two cross-sections (y-z, shelf frame) near the board, m."""
    a_low, a_high = extent_at(section_a, _SEAM_LEVELS)
    b_low, b_high = extent_at(section_b, _SEAM_LEVELS)
    gaps = np.concatenate([b_low - a_high, a_low - b_high])
    gaps = gaps[np.isfinite(gaps) & (gaps > -0.2)]
    return float(np.max([0.0, float(np.min(np.abs(gaps)))])) if gaps.size else 1.0


def at_attach(world: SimWorld, books: list[SimBook], opening_m: float) -> list[SimBook]:
    """The books the fingers really hold after a close on ``books`` (a fault may fire)."""
    if world.fault is None or world.fault_fired:
        return books
    kind, target_id = world.fault
    target = next((b for b in books if b.id == target_id), None)
    if target is None or kind == "drop":
        return books
    near = neighbours(world, target)
    stuck = stacked(target, near, world.initial)
    if kind == "stack" and stuck is not None:
        fire(world, f"stack: {stuck.id} comes out stuck to {target.id}")
        return [*books, stuck]
    if kind == "neighbour":
        fitting = [n for _, n in near if n.thickness_m <= opening_m]
        if fitting:
            other = fitting[0]
            swap(world, target, other)
            fire(world, f"neighbour: the fingers hold {other.id} instead of {target.id}")
            return [other if b is target else b for b in books]
    return books


def in_carry(world: SimWorld) -> bool:
    """Whether an injected drop fires now (the held target is clear of its board)."""
    if world.fault is None or world.fault_fired or world.fault[0] != "drop":
        return False
    target = next((b for b in world.held if b.id == world.fault[1]), None)
    if target is None:
        return False
    front = target.T_shelf_book @ np.array([target.depth_m, 0.0, 0.0, 1.0])
    if float(front[0]) > -DROP_CLEAR_M:
        return False
    fire(world, f"drop: {target.id} slips out on its way from the shelf")
    return True


def swap(world: FaultWorld, target: SimBook, other: SimBook) -> None:
    """Swap two neighbours in the row, keeping the span they fill together."""
    shelf = world.library.shelf(target.shelf)
    left, right = (
        (target, other)
        if target.T_shelf_book[1, 3] > other.T_shelf_book[1, 3]
        else (
            other,
            target,
        )
    )
    top = float(left.T_shelf_book[1, 3]) + left.thickness_m / 2
    T_right = np.array(right.T_shelf_book)
    T_left = np.array(left.T_shelf_book)
    seam = float(left.T_shelf_book[1, 3] - right.T_shelf_book[1, 3]) - 0.5 * (
        left.thickness_m + right.thickness_m
    )
    T_right[1, 3] = top - right.thickness_m / 2
    T_left[1, 3] = top - right.thickness_m - max(seam, 0.0) - left.thickness_m / 2
    world.set_pose(right, T_right, shelf, right.board)
    world.set_pose(left, T_left, shelf, left.board)


def fire(world: FaultWorld, text: str) -> None:
    """Note that the fault fired: logged and marked for the judge."""
    world.fault_fired = text
    world.log(world.now_s, f"injected fault: {text}")
    world.mark("fault", text)
