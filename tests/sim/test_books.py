"""Generated books: the paper's sizes, gaps, leaning on a neighbour, stable ids, the seed."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bookbot_bt.drivers.sim import SimSettings
from bookbot_bt.drivers.sim.books import SimBook, board_books
from bookbot_bt.drivers.sim.geometry import extent_at, lean_of
from bookbot_bt.library import LibraryMap

LEVELS = np.arange(0.0, 0.4, 0.0005)


def _all_boards(library: LibraryMap, seed: int) -> list[list[SimBook]]:
    settings = SimSettings.from_mapping({"seed": seed})
    return [
        board_books(shelf, board.index, settings)
        for shelf in library.shelves.values()
        for board in shelf.boards
    ]


def test_books_have_the_papers_sizes(library: LibraryMap) -> None:
    for books in _all_boards(library, 1):
        for book in books:
            assert 0.008 <= book.thickness_m <= 0.050
            assert 0.200 <= book.height_m <= 0.310
            assert 0.140 <= book.depth_m <= 0.225
            assert 0.0 < book.mass_kg <= 0.400
            assert abs(lean_of(book.T_shelf_book)) <= math.radians(25.0) + 1e-9


def test_books_do_not_overlap_and_stay_inside_the_shelf(library: LibraryMap) -> None:
    for books in _all_boards(library, 2):
        for left, right in itertools.pairwise(books):
            _, right_high = extent_at(right.section(), LEVELS)
            left_low, _ = extent_at(left.section(), LEVELS)
            both = np.isfinite(left_low) & np.isfinite(right_high)
            # the right book's left side never passes the left book's right side
            assert np.all(right_high[both] <= left_low[both] + 1e-6)
        for book in books:
            shelf = library.shelf(book.shelf)
            section = book.section()
            assert section[:, 0].max() <= shelf.length_m / 2 + 1e-9
            assert section[:, 0].min() >= -shelf.length_m / 2 - 1e-9
            assert section[:, 1].min() >= -1e-9  # nothing sinks into the board
            assert book.spine_x_m + book.depth_m <= shelf.depth_m + 1e-9


def test_a_leaning_book_rests_on_its_neighbour(library: LibraryMap) -> None:
    leaning = 0
    for books in _all_boards(library, 3):
        for i, book in enumerate(books):
            lean = lean_of(book.T_shelf_book)
            if abs(lean) < 1e-9:
                continue
            leaning += 1
            low, high = extent_at(book.section(), LEVELS)
            if lean > 0:  # leans left: touches the book before it, or the left panel
                if i == 0:
                    support_gap = float(library.shelf(book.shelf).length_m / 2 - np.nanmax(high))
                else:
                    other_low, _ = extent_at(books[i - 1].section(), LEVELS)
                    both = np.isfinite(other_low) & np.isfinite(high)
                    support_gap = float(np.min(other_low[both] - high[both]))
            else:  # leans right: the next book props it
                _, other_high = extent_at(books[i + 1].section(), LEVELS)
                both = np.isfinite(other_high) & np.isfinite(low)
                support_gap = float(np.min(low[both] - other_high[both]))
            assert abs(support_gap) < 0.001
    assert leaning > 0


def test_gaps_range_from_touching_to_centimetres(library: LibraryMap) -> None:
    gaps = []
    for books in _all_boards(library, 4):
        for left, right in itertools.pairwise(books):
            if abs(lean_of(left.T_shelf_book)) < 1e-9 and abs(lean_of(right.T_shelf_book)) < 1e-9:
                gaps.append(float(left.section()[0, 0] - right.section()[1, 0]))
    gaps_mm = np.array(gaps) * 1e3
    assert np.min(gaps_mm) < 0.01
    assert np.max(gaps_mm) > 20.0
    assert np.mean(gaps_mm < 0.01) > 0.2


def test_same_seed_same_books_and_ids_are_stable(library: LibraryMap) -> None:
    a, b, c = _all_boards(library, 7), _all_boards(library, 7), _all_boards(library, 8)
    ids = [book.id for books in a for book in books]
    assert ids == [book.id for books in b for book in books]
    assert len(set(ids)) == len(ids)
    assert all(
        np.array_equal(x.T_shelf_book, y.T_shelf_book)
        for xs, ys in zip(a, b, strict=True)
        for x, y in zip(xs, ys, strict=True)
    )
    thick_a = [book.thickness_m for books in a for book in books]
    thick_c = [book.thickness_m for books in c for book in books]
    assert thick_a != thick_c


def test_listed_books_are_placed_as_the_map_says(library: LibraryMap) -> None:
    books = board_books(library.shelf("B3"), 0, SimSettings.from_mapping({"seed": 9}))
    assert [b.id for b in books][:2] == ["B3-0-00", "B3-0-01"]
    assert books[0].title == "Atlas"
    # the first book stands 40 mm from the left panel
    assert books[0].section()[:, 0].max() == pytest.approx(0.45 - 0.040)
    assert math.degrees(lean_of(books[3].T_shelf_book)) == pytest.approx(12.0)
