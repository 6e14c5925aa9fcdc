"""Registering a view on the books already seen: the hand's wavering displaces views."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.skills.support.books import ShelfBook, View, merge, to_shelf
from bookbot_bt.skills.support.register import registered, view_shift


def view_at(y_m: float) -> View:
    T = np.eye(4)
    T[:3, 3] = (-0.25, y_m, 0.1)
    return View(T, T, Pose2D(0.0, 0.0, 0.0), np.zeros(6), y_m, 0.0)


def seen(view: View, *spans_mm: tuple[float, float]) -> list[ShelfBook]:
    out = []
    for left, right in spans_mm:
        y_l, y_r = left / 1e3 - view.y_m, right / 1e3 - view.y_m
        out.append(to_shelf(BookPose(y_l, y_r, 0.25, 0.0, y_l - y_r), view))
    return out


ROW_MM = ((100, 92), (92, 60), (60, 51), (51, 20))  # 8, 32, 9, 31 mm


def test_a_displaced_view_is_moved_onto_the_books_seen() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        shift = float(rng.uniform(-8.0, 8.0))
        first = merge((), seen(view_at(0.0), *ROW_MM))
        later = seen(view_at(0.05), *((l_ + shift, r + shift) for l_, r in ROW_MM))
        assert view_shift(first, later) == pytest.approx(-shift / 1e3, abs=1e-6)
        moved = registered(first, later)
        assert [b.y_center_m for b in moved] == pytest.approx(
            [b.y_center_m for b in first], abs=1e-6
        )


def test_thin_books_seen_apart_are_one_book_each_after_registering() -> None:
    first = merge((), seen(view_at(0.0), *ROW_MM))
    later = seen(view_at(0.05), *((l_ + 6.0, r + 6.0) for l_, r in ROW_MM))
    assert len(merge(first, later)) > 4  # as they come: the thin books doubled
    assert len(merge(first, registered(first, later))) == 4


def test_one_look_alike_pair_moves_nothing() -> None:
    first = merge((), seen(view_at(0.0), (100, 70)))
    later = seen(view_at(0.05), (94, 64))
    assert view_shift(first, later) == 0.0


def test_a_book_at_the_image_side_counts_as_cut_by_it() -> None:
    from dataclasses import replace

    from bookbot_bt.skills.support.scan import cut_at_border

    view = view_at(0.0)
    inner, edge = seen(view, (40, 10), (140, 110))
    inner = replace(inner, pose=replace(inner.pose, col_left=200.0, col_right=260.0))
    edge = replace(edge, pose=replace(edge.pose, col_left=2.0, col_right=60.0))
    out = cut_at_border((inner, edge), 512.0)
    assert [b.partial for b in out] == [False, True]
    assert out[1].pose.partial
