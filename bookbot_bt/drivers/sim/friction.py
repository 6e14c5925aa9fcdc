"""Friction while a held book is pulled out of its row: drag on it, and on its neighbours.

A packed row presses its books together: a neighbour of the held book that is itself
pressed on its far side (by a book or the side panel within ``TOUCHING_M``) presses on the
held book, or on the finger between them, with ``neighbour_press_n``; a book leaning on
another adds half its weight times the tangent of its lean. Sliding the held book past
such a neighbour (touching it, or with a finger plate between them) rubs with
``paper_friction`` times that force:

- the drag holds the held book back: the grasp keeps it only while the pads' friction,
  ``2 * friction * grasp force``, beats its weight plus the drag; otherwise the fingers
  slide off and the book stays on the board;
- the same force pulls the neighbour along: it is dragged out with the held book when that
  beats what holds it, its board friction (``board_friction * m g``) plus the rub of its
  own other neighbour.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.faults import seam_m
from bookbot_bt.drivers.sim.geometry import lean_of

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: Books closer than this touch, m.
TOUCHING_M = 0.0005
#: Gravity, m/s^2.
GRAVITY = 9.81


@dataclass(frozen=True)
class Contact:
    """A neighbour the held book rubs against, and the normal force between them (N)."""

    book: SimBook
    normal_n: float


def _overlap_x(a: SimBook, b: SimBook) -> bool:
    a_low, a_high = a.bounds()
    b_low, b_high = b.bounds()
    return bool(a_low[0] < b_high[0] - 1e-4 and b_low[0] < a_high[0] - 1e-4)


def _packed(book: SimBook, away_from: SimBook, row: list[SimBook], half_length_m: float) -> bool:
    """Whether ``book`` is pressed on its side away from ``away_from`` (a book, the panel)."""
    side = 1.0 if book.T_shelf_book[1, 3] > away_from.T_shelf_book[1, 3] else -1.0
    edge = book.section()[:, 0]
    if side > 0 and half_length_m - float(edge.max()) < TOUCHING_M:
        return True
    if side < 0 and float(edge.min()) + half_length_m < TOUCHING_M:
        return True
    for other in row:
        if other is book or other is away_from:
            continue
        dy = float(other.T_shelf_book[1, 3] - book.T_shelf_book[1, 3])
        if dy * side > 0 and abs(dy) < 0.1 and seam_m(book, other) < TOUCHING_M:
            return True
    return False


def _press(world: SimWorld, leaner: SimBook, toward: SimBook, packed: bool) -> float:
    """The normal force between two neighbours, N."""
    force = world.settings.neighbour_press_n if packed else 0.0
    lean = lean_of(leaner.T_shelf_book)
    leans_toward = (toward.T_shelf_book[1, 3] - leaner.T_shelf_book[1, 3]) * lean > 0
    if abs(lean) > math.radians(1.0) and leans_toward:
        force += 0.5 * leaner.mass_kg * GRAVITY * math.tan(min(abs(lean), math.radians(80)))
    return force


def contacts(world: SimWorld, held: SimBook, row: list[SimBook]) -> list[Contact]:
    """The shelf books pressing on the held book (or a finger beside it) in depth."""
    reach = TOUCHING_M + world.hand_model.geometry.thickness_m + world.settings.wedge_m
    half = world.library.shelf(held.shelf).length_m / 2.0
    out = []
    for book in row:
        dy = abs(float(book.T_shelf_book[1, 3] - held.T_shelf_book[1, 3]))
        if book is held or dy > 0.5 * (book.thickness_m + held.thickness_m) + 0.05:
            continue
        if _overlap_x(held, book) and seam_m(held, book) < reach:
            packed = _packed(book, held, row, half)
            normal = max(_press(world, book, held, packed), _press(world, held, book, False))
            if normal > 0.0:
                out.append(Contact(book, normal))
    return out


def pull(world: SimWorld, held: list[SimBook], dx: dict[str, float], force_n: float) -> bool:
    """Rub the held books past their neighbours by ``dx`` (shelf x, per held id).

    Drags the neighbours that give way along; returns False when the drag and the
    weight beat the grasp (the fingers slide off).
    """
    settings = world.settings
    drag_n = 0.0
    for book in held:
        step = dx.get(book.id, 0.0)
        if abs(step) < 1e-6 or float(book.bounds()[1][0]) < 0.0:
            continue  # still, or out of the row
        shelf = world.library.shelf(book.shelf)
        row = [b for b in world.boards[(book.shelf, book.board)] if b.place is Place.SHELF]
        for contact in contacts(world, book, row):
            rub = settings.paper_friction * contact.normal_n
            drag_n += rub
            other = contact.book
            behind = [c for c in contacts(world, other, row) if c.book is not book]
            hold = settings.board_friction * other.mass_kg * GRAVITY + sum(
                settings.paper_friction * c.normal_n for c in behind
            )
            if rub > hold:
                T = np.array(other.T_shelf_book)
                T[0, 3] += step
                world.set_pose(other, T, shelf, other.board)
                other.moved_m += abs(step)
                if not other.history or other.history[-1] != "dragged":
                    world.log(world.now_s, f"{other.id} dragged along by {book.id}")
                    other.history.append("dragged")
    weight_n = sum(b.mass_kg for b in held) * GRAVITY
    return 2.0 * settings.friction * force_n >= weight_n + drag_n
