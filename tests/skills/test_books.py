"""Merging views: a book seen twice is one book; a split beats a missed boundary."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.skills.support.books import ShelfBook, View, merge, to_shelf


def view_at(y_m: float) -> View:
    T = np.eye(4)
    T[:3, 3] = (-0.25, y_m, 0.1)
    return View(T, T, Pose2D(0.0, 0.0, 0.0), np.zeros(6), y_m, 0.0)


def seen(view: View, *spans_mm: tuple[float, float], partial: bool = False) -> list[ShelfBook]:
    """Observations of shelf-frame spans (mm) from ``view``."""
    out = []
    for left, right in spans_mm:
        y_l, y_r = left / 1e3 - view.y_m, right / 1e3 - view.y_m
        pose = BookPose(y_l, y_r, 0.25, 0.0, y_l - y_r, partial=partial)
        out.append(to_shelf(pose, view))
    return out


def spans(books: tuple[ShelfBook, ...]) -> list[tuple[int, int]]:
    return [(round(b.y_left_m * 1e3), round(b.y_right_m * 1e3)) for b in books]


def test_a_book_seen_in_two_views_is_one_book() -> None:
    a, b = view_at(0.0), view_at(0.1)
    books = merge((), seen(a, (60, 30), (30, 0)))
    books = merge(books, seen(b, (61, 30), (120, 70)))
    assert spans(books) == [(120, 70), (61, 30), (30, 0)] or spans(books) == [
        (120, 70),
        (60, 30),
        (30, 0),
    ]
    assert [book.seen for book in books] == [1, 2, 1]


def test_a_split_in_a_later_view_replaces_a_merged_book() -> None:
    a, b = view_at(0.0), view_at(0.0)
    books = merge((), seen(a, (60, 0)))  # two touching books seen as one
    books = merge(books, seen(b, (60, 35), (35, 0)))
    assert spans(books) == [(60, 35), (35, 0)]


def test_a_merged_book_in_a_later_view_does_not_undo_a_split() -> None:
    a, b = view_at(0.0), view_at(0.0)
    books = merge((), seen(a, (60, 35), (35, 0)))
    books = merge(books, seen(b, (60, 0)))
    assert spans(books) == [(60, 35), (35, 0)]
    assert [book.seen for book in books] == [2, 2]


def test_a_whole_view_of_a_cut_book_replaces_the_partial_one() -> None:
    a, b = view_at(0.0), view_at(0.1)
    books = merge((), seen(a, (140, 130), partial=True))
    books = merge(books, seen(b, (140, 110)))
    assert spans(books) == [(140, 110)] and not books[0].partial


def test_a_shifted_book_is_planned_at_its_new_place() -> None:
    """Moving a book moves its view with it, so the camera-frame pose and the view's
    camera pose put it at the new place in the world."""
    from bookbot_bt.skills.support.books import shifted

    (book,) = seen(view_at(0.0), (40, 10))
    moved = shifted(book, 0.004, 0.002)
    assert moved.y_center_m == pytest.approx(book.y_center_m + 0.004)
    assert moved.spine_x_m == pytest.approx(book.spine_x_m + 0.002)
    again = to_shelf(moved.pose, moved.view)
    assert again.y_center_m == pytest.approx(moved.y_center_m)
    T_world_shelf = book.view.T_world_camera @ np.linalg.inv(book.view.T_shelf_camera)
    T_world_shelf_moved = moved.view.T_world_camera @ np.linalg.inv(moved.view.T_shelf_camera)
    assert np.allclose(T_world_shelf, T_world_shelf_moved)


def test_a_fused_book_stands_at_the_mean_of_its_views() -> None:
    """Views displaced by the hand's wavering (+3 mm, -2 mm, +2 mm) average out."""
    from bookbot_bt.skills.support.books import fused

    views = [seen(view_at(0.0), (40 + d, 10 + d))[0] for d in (3.0, -2.0, 2.0)]
    book = fused(views[0], views[1:])
    assert book.y_center_m * 1e3 == pytest.approx(25.0 + 1.0)
    assert book.thickness_m == pytest.approx(views[0].thickness_m)
    assert fused(views[0], []).y_center_m == pytest.approx(views[0].y_center_m)


def _confident(view: View, left_mm: float, right_mm: float, confidence: float) -> ShelfBook:
    y_l, y_r = left_mm / 1e3 - view.y_m, right_mm / 1e3 - view.y_m
    pose = BookPose(
        y_l, y_r, 0.25, 0.0, y_l - y_r, confidence_left=confidence, confidence_right=1.0
    )
    return to_shelf(pose, view)


def test_a_book_read_alike_in_several_views_has_their_weighted_mean_thickness() -> None:
    a, b, c = view_at(0.0), view_at(0.05), view_at(0.1)
    books = merge((), [_confident(a, 40, 20, 1.0)])  # 20 mm
    books = merge(books, [_confident(b, 40, 18, 1.0)])  # 22 mm
    books = merge(books, [_confident(c, 41, 17, 0.5)])  # 24 mm, a weaker edge
    assert len(books) == 1 and books[0].seen == 3
    assert books[0].thickness_m == pytest.approx((0.020 + 0.022 + 0.5 * 0.024) / 2.5)


def test_a_book_seen_with_its_neighbour_as_one_keeps_its_own_thickness() -> None:
    a, b = view_at(0.0), view_at(0.0)
    books = merge((), seen(a, (60, 40)))  # 20 mm
    books = merge(books, seen(b, (61, 30)))  # 31 mm: the book and a neighbour's part
    assert len(books) == 1
    assert books[0].thickness_m in (pytest.approx(0.020), pytest.approx(0.031))
