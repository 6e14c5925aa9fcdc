"""Rows that can stand, and props that a leaning book pushes over (the static tip check)."""

from __future__ import annotations

import math

import pytest

from bookbot_bt.drivers.sim import tipping
from bookbot_bt.drivers.sim.books import board_books, place_books
from bookbot_bt.drivers.sim.geometry import lean_of
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.drivers.sim.settle import settle
from bookbot_bt.drivers.sim.world import SimWorld
from bookbot_bt.library import BookSpec, LibraryMap
from tests.sim.conftest import WorldFactory

PAPER = {"fill": 1.0, "fill_min": 0.8, "thickness_min_mm": 8.0, "thickness_max_mm": 60.0}


def test_a_book_leaning_less_than_its_self_standing_angle_rights_itself() -> None:
    # a 60 mm, 0.21 m book: its centre of mass is over its base until atan(60/210) = 16 deg
    assert math.degrees(tipping.self_standing_rad(0.21, 0.06)) == pytest.approx(15.9, abs=0.1)
    assert tipping.overturn_kgm(0.4, 0.21, 0.06, math.radians(10.0)) < 0.0
    # 0.3 kg, 0.25 m, 30 mm at 20 deg: 0.3 (0.125 sin 20 - 0.015 cos 20) = 8.6 g mNm
    moment = tipping.overturn_kgm(0.3, 0.25, 0.03, math.radians(20.0))
    assert moment == pytest.approx(0.3 * (0.125 * 0.3420 - 0.015 * 0.9397), rel=1e-3)


def _row(prop_thickness_m: float, prop_mass_kg: float, gap_m: float) -> list[BookSpec]:
    """A 40 mm book at the left panel, a gap, a prop, and a heavy book leaning on it."""
    return [
        BookSpec(0.04, 0.28, 0.2, 0.3, 0.0, 0.0, 0.0),
        BookSpec(prop_thickness_m, 0.26, 0.2, prop_mass_kg, gap_m, 0.0, 0.0),
        BookSpec(0.035, 0.28, 0.2, 0.4, 0.0, math.radians(20.0), 0.0),
    ]


def _placed(library: LibraryMap, specs: list[BookSpec]) -> list[tipping.Standing]:
    return list(place_books(specs, library.shelf("A1"), 1, 0))


def test_a_thin_free_standing_prop_cannot_hold_a_heavy_lean(library: LibraryMap) -> None:
    half = library.shelf("A1").length_m / 2
    thin = _placed(library, _row(0.012, 0.12, 0.06))
    # the lean pushes 0.4 (0.14 sin 20 - 0.0175 cos 20) = 12.6 g mNm; the prop resists
    # 0.12 x 0.006 = 0.7 and the book 6 cm beyond it is too far to catch it upright
    assert tipping.falling_prop(thin, 2, half, 0.35) == 1
    assert not tipping.stands(thin, 2, half, 0.35)
    # a heavy, thick prop holds it (0.4 x 0.03 = 12 g mNm, against 10.3 once the friction
    # has carried part of the lean's weight)...
    assert tipping.stands(_placed(library, _row(0.06, 0.4, 0.06)), 2, half, 0.35, safety=1.0)
    # ... and so does the thin one when the next book touches it: the chain reaches the panel
    assert tipping.stands(_placed(library, _row(0.012, 0.12, 0.0)), 2, half, 0.35)


@pytest.mark.parametrize("seed", [7000, 7001, 7002])
def test_generated_rows_can_stand(library: LibraryMap, seed: int) -> None:
    settings = SimSettings.from_mapping(
        {"seed": seed, "lean_fraction": 0.4, "lean_max_deg": 20.0, **PAPER}
    )
    leaning = 0
    for shelf in library.shelves.values():
        for board in shelf.boards:
            row = board_books(shelf, board.index, settings)
            for k, book in enumerate(row):
                lean = abs(lean_of(book.T_shelf_book))
                if lean < math.radians(1.0):
                    continue
                leaning += 1
                assert lean > tipping.self_standing_rad(book.height_m, book.thickness_m)
                assert lean <= math.radians(20.0) + 1e-9
                assert tipping.stands(row, k, shelf.length_m / 2, settings.paper_friction)
    assert leaning >= 20  # leaning books are still generated


def test_a_lean_pushes_its_thin_prop_over_like_a_domino(make_world: WorldFactory) -> None:
    world: SimWorld = make_world(seed=0)
    shelf = world.library.shelf("A1")
    row = place_books(_row(0.012, 0.12, 0.06), shelf, 1, 0)
    for book in world.boards[("A1", 1)]:
        del world.books[book.id]
    world.boards[("A1", 1)] = row
    world.books.update((b.id, b) for b in row)
    before = [lean_of(b.T_shelf_book) for b in row]
    assert settle(world, "A1", 1) >= 2
    after = [lean_of(b.T_shelf_book) for b in row]
    assert after[0] == pytest.approx(before[0])  # the book at the panel catches the prop
    assert after[1] > math.radians(8.0)  # the prop turned over onto it (6 cm at 0.26 m)
    assert after[2] > before[2] + math.radians(5.0)  # and the heavy book after it
    assert any("pushed over" in event for event in world.events)


def test_a_heavy_prop_holds_and_nothing_moves(make_world: WorldFactory) -> None:
    world: SimWorld = make_world(seed=0)
    shelf = world.library.shelf("A1")
    row = place_books(_row(0.06, 0.4, 0.06), shelf, 1, 0)
    world.boards[("A1", 1)] = row
    before = [lean_of(b.T_shelf_book) for b in row]
    assert settle(world, "A1", 1) == 0
    assert [lean_of(b.T_shelf_book) for b in row] == before
