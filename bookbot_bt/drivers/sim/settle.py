"""Leaning books that lose their prop fall onto the next support.

A leaning book rests on its bottom corner on the leaning side and on whatever it leans
against (a book, the side panel). When that is taken away (the book it leaned on is pulled
out, a book is dropped), nothing holds it: it turns further about its resting corner until
it meets the next support, a book or the panel, or lies nearly flat on the board (88 deg).
The fall is taken as instant (a book falls 20 degrees in about a tenth of a second).
A book that comes to lean on a prop that cannot hold it (`bookbot_bt.drivers.sim.tipping`:
its weight's moment about its far bottom edge, and its neighbours', against the lean's
push) pushes that prop over too, like a domino: the prop turns about its far bottom edge
onto its next support, and the leaning book falls after it (MuJoCo's rows showed it; the
first rules let a 0.3 kg book lean on a 12 mm one for good).

`settle` checks the leaning books of one board; the world calls it while a held book
moves and after a release.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.sim import tipping
from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.contact import about_corner
from bookbot_bt.drivers.sim.geometry import FloatArray, lean_of, section

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: Books leaning less than this stand on their own, rad.
STANDING = math.radians(1.0)
#: The step of the search for the next support, rad.
STEP = math.radians(1.0)
#: The flattest a fallen book lies, rad.
FLAT = math.radians(88.0)
#: Books further apart than this along the board cannot touch in a fall, m.
NEAR_M = 0.35
#: Passes over a board: each lets books fall and one prop be pushed over.
PASSES = 8


def polygons_overlap(a: FloatArray, b: FloatArray, tolerance_m: float = 1e-5) -> bool:
    """Whether two convex polygons (N x 2) overlap by more than ``tolerance_m``."""
    a_low, a_high, b_low, b_high = a.min(axis=0), a.max(axis=0), b.min(axis=0), b.max(axis=0)
    if np.any(a_high <= b_low + tolerance_m) or np.any(b_high <= a_low + tolerance_m):
        return False
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        lengths = np.linalg.norm(normals, axis=1)
        for normal, length in zip(normals, lengths, strict=True):
            if length < 1e-12:
                continue
            n = normal / length
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() + tolerance_m or pb.max() <= pa.min() + tolerance_m:
                return False
    return True


def _depth_overlap(a: SimBook, b: SimBook) -> bool:
    a_low, a_high = a.bounds()
    b_low, b_high = b.bounds()
    return bool(a_low[0] < b_high[0] and b_low[0] < a_high[0])


def _blocked(book: SimBook, T: FloatArray, others: Sequence[SimBook], half_length_m: float) -> str:
    """What stops ``book`` at pose ``T`` ("" when nothing does)."""
    poly = section(T, book.thickness_m, book.height_m)
    if poly[:, 0].max() > half_length_m + 1e-6 or poly[:, 0].min() < -half_length_m - 1e-6:
        return "the side panel"
    y = float(T[1, 3])
    for other in others:
        if other is book or abs(float(other.T_shelf_book[1, 3]) - y) > NEAR_M:
            continue
        if _depth_overlap(book, other) and polygons_overlap(poly, other.section()):
            return other.id
    return ""


def settle(
    world: SimWorld, shelf_id: str, board: int, near_y_m: Sequence[float] | None = None
) -> int:
    """Let the unsupported leaning books of a board fall, and the props they push over;
    how many fell.

    With ``near_y_m``, only the books within `NEAR_M` of one of those shelf y are checked
    (those a moving book can have propped)."""
    shelf = world.library.shelf(shelf_id)
    row = [b for b in world.boards[(shelf_id, board)] if b.place is Place.SHELF]
    obstacles = row + [b for b in world.held if (b.shelf, b.board) == (shelf_id, board)]
    half = shelf.length_m / 2.0
    fallen = 0
    for _ in range(PASSES):  # a fall may take away the prop of another book, or push one
        changed = False
        for book in row:
            y = float(book.T_shelf_book[1, 3])
            if near_y_m is not None and all(abs(y - near) > NEAR_M for near in near_y_m):
                continue
            lean = lean_of(book.T_shelf_book)
            if abs(lean) < STANDING or abs(lean) >= FLAT - 1e-6:
                continue
            side = 1.0 if lean > 0 else -1.0
            if _fall(world, book, side, obstacles, half, "lost its prop and fell"):
                fallen += 1
                changed = True
        pushed = _push_over(world, row, half, near_y_m)
        if pushed is not None:
            prop, side, by = pushed
            if _fall(world, prop, side, obstacles, half, f"was pushed over by {by}"):
                fallen += 1
                changed = True
        if not changed:
            break
    return fallen


def _fall(
    world: SimWorld,
    book: SimBook,
    side: float,
    obstacles: Sequence[SimBook],
    half_length_m: float,
    why: str,
) -> bool:
    """Turn ``book`` about its bottom edge on ``side`` until it meets the next support;
    False when it is already resting on one."""
    half_m = book.thickness_m / 2.0
    T0 = book.T_shelf_book
    if _blocked(book, about_corner(T0, half_m, side * STEP, side), obstacles, half_length_m):
        return False
    start = side * lean_of(T0)
    angle, stop = start, ""
    while angle + STEP <= FLAT:
        T = about_corner(T0, half_m, side * (angle + STEP - start), side)
        stop = _blocked(book, T, obstacles, half_length_m)
        if stop:
            break
        angle += STEP
    shelf = world.library.shelf(book.shelf)
    world.set_pose(book, about_corner(T0, half_m, side * (angle - start), side), shelf, book.board)
    book.history.append(f"fell to {math.degrees(angle):.0f} deg")
    onto = f"onto {stop}" if stop else "flat on the board"
    world.log(world.now_s, f"{book.id} {why} {onto} (lean {math.degrees(angle):.0f} deg)")
    return True


def _push_over(
    world: SimWorld, row: list[SimBook], half_length_m: float, near_y_m: Sequence[float] | None
) -> tuple[SimBook, float, str] | None:
    """The first prop a leaning book pushes over (`tipping`, in statics: no margin, which
    only generated rows keep): (prop, side, by whom)."""
    ordered = sorted(row, key=lambda b: -float(b.T_shelf_book[1, 3]))
    friction = world.settings.paper_friction
    for k, book in enumerate(ordered):
        y = float(book.T_shelf_book[1, 3])
        if near_y_m is not None and all(abs(y - near) > 2 * NEAR_M for near in near_y_m):
            continue
        lean = lean_of(book.T_shelf_book)
        if abs(lean) < STANDING or abs(lean) >= FLAT - 1e-6:
            continue
        prop = tipping.falling_prop(ordered, k, half_length_m, friction, safety=1.0)
        if prop is not None and 0 <= prop < len(ordered):
            return ordered[prop], 1.0 if lean > 0 else -1.0, book.id
    return None
