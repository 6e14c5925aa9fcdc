"""The catalogue's row of thicknesses tells the target from its look-alikes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bookbot_bt.perception.pose import BookPose
from bookbot_bt.skills.support.books import ShelfBook, to_shelf
from bookbot_bt.skills.support.row import (
    GAP_COST,
    MATCH_BONUS,
    MISMATCH_CAP,
    Candidate,
    align,
    anchor_costs,
    book,
    candidates,
    hole,
    seen_row,
    split_cost,
)
from bookbot_bt.skills.support.row_choice import RowRule, choose, target_of
from tests.skills.test_books import view_at

MM = 1e-3


def _best(costs: list[float]) -> int:
    return int(np.argmin(costs))


def _best_candidate(found: list[Candidate]) -> Candidate:
    return min(found, key=lambda c: c.cost)


def test_the_row_singles_out_the_target_among_books_of_its_thickness() -> None:
    # two 20 mm books in view; only the second has the catalogue's neighbours
    seen = [m * MM for m in (31.0, 20.2, 44.0, 12.0, 26.0, 19.6, 38.5, 9.0)]
    row = [m * MM for m in (12.5, 25.0, 20.0, 39.0, 8.0)]
    costs = anchor_costs(seen, row, 2)
    assert _best(costs) == 5
    assert costs[1] - costs[5] > 4.0


def test_a_book_missing_or_unlisted_and_a_missed_seam_are_tolerated() -> None:
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(40):
        board = list(rng.uniform(8, 60, size=30))
        k = 15
        row = [t + rng.uniform(-2, 2) for t in board[k - 3 : k + 4]]
        seen = list(board[k - 6 : k + 7])
        seen = [t + rng.normal(0, 1.0) for t in seen]
        del seen[4]  # a neighbour the catalogue lists is not on the board
        seen.insert(8, float(rng.uniform(8, 60)))  # an unlisted book right of the target
        seen[9:11] = [seen[9] + seen[10]]  # two books seen as one
        # the target is seen[5] (one book removed before it)
        hits += _best(anchor_costs([t * MM for t in seen], [t * MM for t in row], 3)) == 5
    assert hits >= 36


def test_an_alignment_may_run_past_the_view_for_free_but_pays_for_mismatches() -> None:
    row = [10 * MM, 30 * MM, 50 * MM]
    assert align(row, []) == 0.0
    assert align(row, [book(t * MM) for t in (10, 30, 50)]) < align(
        row, [book(t * MM) for t in (50, 10, 30)]
    )


ROW = [m * MM for m in (14.0, 33.0, 21.0, 45.0, 27.0, 9.0, 38.0)]  # target 45 at 3


def _target(seen: list[float | tuple[float, ...]], index: int = 3) -> Candidate:
    """The best candidate for ROW's target over books of these thicknesses (mm; a
    tuple is a hole of that width)."""
    items = [hole(t[0] * MM) if isinstance(t, tuple) else book(t * MM) for t in seen]
    return _best_candidate(candidates(items, ROW, index))


def test_a_neighbour_seen_merged_with_the_next_is_still_a_fit() -> None:
    # 27 and 9 seen as one 36 mm book
    found = _target([40.0, 14.2, 32.6, 21.5, 44.6, 36.3, 38.4, 25.0])
    assert (found.first, found.last, found.part) == (4, 4, "whole")
    assert found.sides < -4.0


def test_a_neighbour_seen_split_at_a_faint_boundary_is_still_a_fit() -> None:
    # 33 seen as 12 + 21 with a faint boundary between them
    items = [book(t * MM) for t in (14.0, 12.0)]
    items += [book(21.0 * MM, confidence_left=0.2), book(21.0 * MM), book(45.0 * MM)]
    items += [book(t * MM) for t in (27.0, 9.0, 38.0)]
    found = _best_candidate(candidates(items, ROW, 3))
    assert found.first == 4 and found.part == "whole"
    assert split_cost(0.2) < split_cost(1.0)  # a strong boundary is rarely inside a book


def test_a_neighbour_seen_as_two_pieces_with_a_faded_middle_is_still_a_fit() -> None:
    # 33 seen as its two edges, 4 mm each, with a 25 mm hole between them where the stripe
    # faded (faint boundaries on the hole's side): the span is the book
    faded = [book(14 * MM), book(4 * MM, 1.0, 0.3), hole(25 * MM), book(4 * MM, 0.3, 1.0)]
    faded += [book(t * MM) for t in (21.0, 45.0, 27.0, 9.0, 38.0)]
    found = _best_candidate(candidates(faded, ROW, 3))
    assert (found.first, found.part) == (5, "whole")
    clean = _best_candidate(candidates([book(t * MM) for t in ROW], ROW, 3))
    assert found.sides < clean.sides + 2.5  # nearly the whole row's evidence, not a gap's


def test_the_target_unseen_where_its_neighbours_fit_is_not_taken_for_a_look_alike() -> None:
    # 33 21 [the 45 not seen: a 47 mm hole] 27 9, and further right a 45 with a 27 and a 9
    view = view_at(0.0)
    spans = [(186.0, 153.0), (153.0, 132.0), (85.0, 58.0), (58.0, 49.0)]
    spans += [(0.0, -45.0), (-45.0, -72.0), (-72.0, -81.0)]
    books = _books(view, spans)
    blind = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True)
    assert not isinstance(blind, str) and blind.book.y_left_m == pytest.approx(0.0)
    found = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True, window_m=(0.1, 0.15))
    assert isinstance(found, str) and "fits best unseen" in found
    assert "+132 to +85 mm" in found  # where it is: the hole
    # a hole outside the catalogue's window is no place for it
    far = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True, window_m=(-0.2, 0.05))
    assert not isinstance(far, str) and far.book.y_left_m == pytest.approx(0.0)


def test_a_missing_and_an_unlisted_neighbour_are_tolerated() -> None:
    # 21 is not on the board; an unlisted 16 mm book stands right of the target
    found = _target([14.0, 33.2, 45.5, 16.0, 27.2, 9.1, 38.0])
    assert found.first == 2 and found.part == "whole"


def test_a_neighbour_perception_lost_fits_the_hole_it_leaves() -> None:
    with_hole = _target([14.0, 33.0, (22.0,), 45.0, 27.0, 9.0])
    without = _target([14.0, 33.0, 45.0, 27.0, 9.0])
    assert with_hole.first == 3 and without.first == 2
    assert with_hole.cost < without.cost  # the hole is evidence the listed book is there
    # a hole too narrow for the listed book is no place for it
    narrow = candidates([book(33 * MM), hole(10 * MM), book(45 * MM)], ROW, 3)
    wide = candidates([book(33 * MM), hole(22 * MM), book(45 * MM)], ROW, 3)
    assert _best_candidate(narrow).cost > _best_candidate(wide).cost


def test_every_book_read_a_few_millimetres_thin_still_fits() -> None:
    # a scan from farther off reads rounded spines 3 mm thin, every one alike
    thin = _target([t - 3.0 for t in (14.0, 33.0, 21.0, 45.0, 27.0, 9.0, 38.0)])
    assert thin.first == 3 and thin.cost < -10.0


def test_the_target_seen_merged_with_its_neighbour_is_re_split_at_its_thickness() -> None:
    view = view_at(0.0)
    spans = [(150.0, 136.0), (136.0, 103.0), (103.0, 82.0), (82.0, 10.0), (10.0, -1.0)]
    books = _books(view, spans)  # 45 and 27 seen as one 72 mm book; then 11 (9)
    found = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True)
    assert not isinstance(found, str), found
    assert found.candidate.part == "left"
    assert found.book.y_left_m == pytest.approx(0.082)
    assert found.book.thickness_m == pytest.approx(0.045)
    # the camera-frame observation moved alike: a plan from it lands on the part
    assert found.book.pose.y_left - found.book.pose.y_right == pytest.approx(0.045)
    assert found.book.pose.confidence_right == 0.0


def test_two_books_seen_for_the_target_are_joined() -> None:
    view = view_at(0.0)
    spans = [(150.0, 136.0), (136.0, 103.0), (103.0, 82.0), (82.0, 60.0), (60.0, 37.0)]
    spans += [(37.0, 10.0), (10.0, 1.0)]
    books = _books(view, spans, faint=frozenset({3}))  # 45 seen as 22 + 23, the boundary faint
    found = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True)
    assert not isinstance(found, str), found
    assert found.book.y_left_m == pytest.approx(0.082)
    assert found.book.y_right_m == pytest.approx(0.037)


def test_the_targets_own_thickness_alone_is_not_a_fit() -> None:
    # a 45 mm book, and around it nothing the row lists
    view = view_at(0.0)
    spans = [(150.0, 98.0), (98.0, 45.0), (45.0, 0.0), (0.0, -60.0), (-60.0, -62.0)]
    books = _books(view, spans)
    found = choose(books, ROW, 3, 45 * MM, lambda b: True, lambda b: True)
    assert isinstance(found, str) and "neighbours do not fit" in found


def test_two_places_that_fit_alike_are_not_a_find() -> None:
    # the row's 21-45-27 run stands twice on the board
    view = view_at(0.0)
    spans = [(200.0, 179.0), (179.0, 134.0), (134.0, 107.0), (100.0, 79.0), (79.0, 34.0)]
    spans += [(34.0, 7.0)]
    books = _books(view, spans)
    row = [21 * MM, 45 * MM, 27 * MM]
    found = choose(books, row, 1, 45 * MM, lambda b: True, lambda b: True)
    assert isinstance(found, str) and "about as well" in found
    # with a window that holds only one of them, it is found
    one = choose(books, row, 1, 45 * MM, lambda b: b.y_center_m < 0.09, lambda b: True)
    assert not isinstance(one, str) and one.book.y_left_m == pytest.approx(0.079)


def test_seen_row_puts_holes_between_books_and_for_books_cut_by_the_border() -> None:
    view = view_at(0.0)
    books = _books(view, [(100.0, 80.0), (60.0, 40.0), (40.0, 20.0)])
    books += _books(view, [(20.0, 5.0)], partial=True)
    items, owners = seen_row(books)
    assert [round(i.width_m * 1e3) for i in items] == [20, 20, 20, 20, 15]
    assert [i.hole for i in items] == [False, True, False, False, True]
    assert owners[1] is None and owners[4] is None and owners[0] is books[0]


def test_a_hole_candidate_has_no_book() -> None:
    owners: list[ShelfBook | None] = [None]
    with pytest.raises(ValueError):
        target_of(Candidate(0, 0, "whole", 0.0, 0.0), owners, 0.02)


def test_an_unlisted_book_costs_the_same_as_a_missing_one() -> None:
    assert align([20 * MM], [book(50 * MM)]) == pytest.approx(
        min(GAP_COST, MISMATCH_CAP - MATCH_BONUS)
    )
    assert RowRule().evidence > 0.0 and math.isfinite(RowRule().accept)


def _books(
    view: object,
    spans_mm: list[tuple[float, float]],
    faint: frozenset[int] = frozenset(),
    **kw: bool,
) -> list[ShelfBook]:
    """Books of shelf-frame spans (mm) seen from ``view``; the boundary after book i is
    faint (confidence 0.1) for i in ``faint``."""
    assert hasattr(view, "y_m")
    out = []
    for i, (left, right) in enumerate(spans_mm):
        y_l, y_r = left / 1e3 - view.y_m, right / 1e3 - view.y_m
        pose = BookPose(
            y_l,
            y_r,
            0.25,
            0.0,
            y_l - y_r,
            partial=bool(kw.get("partial", False)),
            confidence_left=0.1 if i - 1 in faint else 1.0,
            confidence_right=0.1 if i in faint else 1.0,
        )
        out.append(to_shelf(pose, view))  # type: ignore[arg-type]
    return out
