"""Where the fingers enter beside a book: the gaps the close look saw, the clearances."""

from __future__ import annotations

import math

import pytest

from bookbot_bt.skills.support.gaps import LASER_HEIGHT_M, side_gaps
from bookbot_bt.skills.support.opening import clearance_m, entry_between
from tests.skills.test_balance import book, view_at

MM = 1e-3
KW = dict(finger_m=1.5 * MM, edge_m=2 * MM, tip_m=6 * MM, least_m=5 * MM, most_m=15 * MM)


def test_side_gaps_are_the_free_space_to_the_nearest_books() -> None:
    v = view_at(0.0)
    row = [book(v, 80, 45), book(v, 44, 14), book(v, 10, -10), book(v, -10, -30)]
    left, right = side_gaps(row[2], row)
    assert left == pytest.approx(4 * MM, abs=1e-6)
    assert right == pytest.approx(0.0, abs=1e-6)


def test_a_side_with_no_book_seen_is_open() -> None:
    v = view_at(0.0)
    row = [book(v, 10, -10), book(v, -12, -30)]
    left, right = side_gaps(row[0], row)
    assert left is None
    assert right == pytest.approx(2 * MM, abs=1e-6)


def test_a_neighbour_leaning_onto_the_book_narrows_the_gap_at_the_top() -> None:
    v = view_at(0.0)
    lean = 3.0
    # 10 mm apart on the laser line; leaning -3 deg (top toward the target on its right)
    neighbour = book(v, 60, 20, lean_deg=-lean)
    target = book(v, 10, -10)
    left, _ = side_gaps(target, [neighbour, target])
    assert left is not None
    top = 0.21 - LASER_HEIGHT_M
    assert left == pytest.approx(10 * MM - top * math.tan(math.radians(lean)), abs=2e-4)


def test_clearance_is_never_less_than_the_least_and_grows_with_the_gap() -> None:
    assert clearance_m(None, **KW) == pytest.approx(5 * MM)
    assert clearance_m(0.0, **KW) == pytest.approx(5 * MM)
    # centred in a 20 mm gap: (20 + 6 - 1.5 - 2) / 2
    assert clearance_m(20 * MM, **KW) == pytest.approx(11.25 * MM)
    assert clearance_m(60 * MM, **KW) == pytest.approx(15 * MM)


def test_the_gripper_shifts_toward_the_wider_gap_within_its_opening() -> None:
    entry = entry_between(20 * MM, 0.0, **KW)
    assert entry.left_m == pytest.approx(11.25 * MM)
    assert entry.right_m == pytest.approx(5 * MM)
    assert entry.shift_m == pytest.approx(3.125 * MM)
    assert entry.margin_m == pytest.approx(16.25 * MM)
    # the gripper opens only 12 mm beyond the book: the wider side gives way first
    tight = entry_between(20 * MM, 0.0, **KW, room_m=12 * MM)
    assert tight.margin_m == pytest.approx(12 * MM)
    assert tight.right_m == pytest.approx(5 * MM)
    both = entry_between(20 * MM, 20 * MM, **KW, room_m=12 * MM)
    assert both.left_m == pytest.approx(6 * MM) and both.right_m == pytest.approx(6 * MM)
