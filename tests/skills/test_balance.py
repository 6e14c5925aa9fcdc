"""The row's thickness balance: a second book that left with the target shows in it."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.skills.support.balance import balance, common_span, visible_m
from bookbot_bt.skills.support.books import ShelfBook, View, to_shelf


def view_at(y_m: float) -> View:
    T = np.eye(4)
    T[:3, 3] = (-0.25, y_m, 0.1)
    return View(T, T, Pose2D(0.0, 0.0, 0.0), np.zeros(6), y_m, 0.0)


def book(view: View, left_mm: float, right_mm: float, lean_deg: float = 0.0) -> ShelfBook:
    y_l, y_r = left_mm / 1e3 - view.y_m, right_mm / 1e3 - view.y_m
    lean = math.radians(lean_deg)
    return to_shelf(BookPose(y_l, y_r, 0.25, lean, (y_l - y_r) * math.cos(lean)), view)


#: A row around a 20 mm target at y 0: two books each side.
ROW = [(80, 45), (44, 11), (10, -10), (-11, -21), (-22, -60)]
SEEN = (-0.12, 0.12)


def before() -> list[ShelfBook]:
    v = view_at(0.0)
    return [book(v, *span) for span in ROW]


def weigh(after: list[ShelfBook], held_mm: float = 20.0) -> float:
    rows = before()
    out = balance(rows, after, rows[2], held_mm / 1e3, SEEN)
    assert out is not None
    assert out.books == 5 and out.partner_m == pytest.approx(0.010)
    return out.unheld_m * 1e3


def test_the_target_alone_taken_balances() -> None:
    v = view_at(0.002)  # the hand wavered by 2 mm between the views
    after = [book(v, left + 2, right + 2) for left, right in (ROW[0], ROW[1], ROW[3], ROW[4])]
    assert weigh(after) == pytest.approx(0.0, abs=0.5)


def test_a_neighbour_gone_with_the_target_is_a_stack() -> None:
    v = view_at(0.0)
    after = [book(v, *span) for span in (ROW[0], ROW[1], ROW[4])]
    unheld = weigh(after)
    assert unheld == pytest.approx(10.0, abs=0.5)
    rows = before()
    out = balance(rows, after, rows[2], 0.020, SEEN)
    assert out is not None and out.stack(0.7, 0.005)


def test_a_neighbour_fallen_into_the_gap_is_no_stack() -> None:
    """The 33 mm neighbour lost its prop and leans 25 degrees into the gap: wider at the
    laser's line, and nearer; its thickness is the same."""
    v = view_at(0.0)
    width = 33.0 / math.cos(math.radians(25.0))
    after = [book(v, *ROW[0]), book(v, 30, 30 - width, -25.0), book(v, *ROW[3]), book(v, *ROW[4])]
    assert weigh(after) == pytest.approx(0.0, abs=0.5)


def test_a_spine_seen_split_is_no_stack() -> None:
    v = view_at(0.0)
    after = [book(v, 80, 62), book(v, 62, 45), book(v, *ROW[1]), book(v, *ROW[3]), book(v, *ROW[4])]
    rows = before()
    out = balance(rows, after, rows[2], 0.020, SEEN)
    assert out is not None and not out.stack(0.7, 0.005)


def test_books_outside_both_views_are_not_weighed() -> None:
    rows = before()
    out = balance(rows, [], rows[2], 0.020, (-0.015, 0.015))
    assert out is None  # only the target lies wholly within: nothing to weigh it against


def test_a_view_takes_in_its_field_at_the_spines() -> None:
    low, high = visible_m(view_at(0.1), 0.25, 500.0, 500)
    assert low == pytest.approx(0.1 - 0.125) and high == pytest.approx(0.1 + 0.125)


def test_a_later_view_that_finds_none_of_the_row_again_is_no_evidence() -> None:
    """No book of the row seen again: nothing registers the two views, so nothing is
    concluded."""
    rows = before()
    v = view_at(0.0)
    after = [book(v, 200, 180)]  # a book beyond the row, not seen before
    assert balance(rows, after, rows[2], 0.020, SEEN) is None


def test_a_later_view_that_finds_only_a_neighbour_registers_by_it() -> None:
    """Only the target's nearest neighbour seen again (the others lost): it registers the
    views as a last resort, and what the later view does not see weighs as gone, so a
    lost view errs toward a stack (a retry), never toward passing one."""
    rows = before()
    v = view_at(0.0)
    after = [book(v, *ROW[1])]
    out = balance(rows, after, rows[2], 0.020, SEEN)
    assert out is not None and out.stack(0.6, 0.005)
    # all of the row seen again but the target: it balances
    after = [book(v, *span) for span in (ROW[0], ROW[1], ROW[3], ROW[4])]
    out = balance(rows, after, rows[2], 0.020, SEEN)
    assert out is not None and not out.stack(0.6, 0.005)


def test_slivers_are_not_weighed() -> None:
    """A 3 mm "book" (a seam found in a spine's decoration) seen before and not after."""
    v = view_at(0.0)
    rows = [*before(), book(v, -61, -64)]
    after = [book(v, *span) for span in (ROW[0], ROW[1], ROW[3], ROW[4])]
    out = balance(rows, after, rows[2], 0.020, SEEN)
    assert out is not None and out.unheld_m == pytest.approx(0.0, abs=5e-4)


def test_with_only_the_neighbours_seen_before_they_register_the_views() -> None:
    """The close look saw only the target and its two neighbours whole; the left one (a
    thin book) came out stuck to the target: the right one, seen again, registers the
    views, and the thickness that left beyond the width held is the stack's."""
    v = view_at(0.0)
    rows = [book(v, 20, 10), book(v, 9, -9), book(v, -10, -50)]
    later = view_at(0.0)
    after = [book(later, -12, -52), book(later, 90, 60)]  # seen 2 mm to the right now
    out = balance(rows, after, rows[1], 0.018, (-0.12, 0.12))
    assert out is not None
    assert out.unheld_m == pytest.approx(0.010, abs=1e-6) and out.stack(0.6, 0.005)
    # the same, with the thin neighbour still there: nothing left beyond the book held
    after.append(book(later, 18, 8))
    out = balance(rows, after, rows[1], 0.018, (-0.12, 0.12))
    assert out is not None and not out.stack(0.6, 0.005)


def test_a_book_cut_by_the_earlier_views_border_is_weighed_in_both() -> None:
    """The close look saw the book beyond the right neighbour cut by its image's border
    (its left 12 mm); the later view sees it whole. Left out of the earlier view, its
    share of the window weighed as having come back and hid the stack of the right
    neighbour (paper seed 7014); weighed in both, the stack shows."""
    v = view_at(0.0)
    rows = [book(v, 44, 11), book(v, 10, -10), book(v, -11, -21)]
    cut = [replace(book(v, -22, -34), partial=True)]  # 12 mm of a 38 mm book seen
    after = [book(v, 44, 11), book(v, -22, -60)]  # the target and its right neighbour gone
    seen = (-0.12, 0.12)
    blind = balance(rows, after, rows[1], 0.020, seen)
    assert blind is not None and not blind.stack(0.6, 0.005)
    weighed = balance(rows, after, rows[1], 0.020, seen, cut)
    assert weighed is not None and weighed.stack(0.6, 0.005)
    assert weighed.unheld_m == pytest.approx(0.010, abs=1e-3)
    # the target alone taken balances, the cut book weighed alike in both views
    after.append(book(v, -11, -21))
    alone = balance(rows, after, rows[1], 0.020, seen, cut)
    assert alone is not None and alone.unheld_m == pytest.approx(0.0, abs=1e-3)


def test_a_neighbour_seen_whole_near_the_earlier_views_border_is_weighed() -> None:
    """The close look (centred 50 mm left of the target: the camera looks from beside the
    hand) saw the right neighbour whole 7 mm inside its border; the later view, centred on
    the target, takes in all of its place. The span both views weigh keeps it, so the
    neighbour gone with the target shows; a 10 mm margin on the earlier view too left it
    out of the window and the stack passed."""
    earlier, later = view_at(0.050), view_at(0.0)
    fx, width_px = 500.0, 500  # each view takes in +-125 mm at 0.25 m
    low, high = common_span(earlier, later, 0.25, fx, width_px)
    assert low == pytest.approx(-0.075 + 0.003) and high == pytest.approx(0.115)
    rows = [book(earlier, 44, 11), book(earlier, 10, -10), book(earlier, -12, -68)]
    after = [book(later, 44, 11)]  # the target and its 56 mm right neighbour gone
    out = balance(rows, after, rows[1], 0.020, (low, high))
    assert out is not None and out.stack(0.6, 0.005)
    assert out.unheld_m == pytest.approx(0.056, abs=1e-3)
    # the same views with the old margins: the neighbour is out of the window, unweighed
    old = balance(rows, after, rows[1], 0.020, (low + 0.007, high))
    assert old is None or not old.stack(0.6, 0.005)
