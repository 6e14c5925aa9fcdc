"""Where a book can go back: the gap left on a board, from a fresh scan."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.skills.support.books import ShelfBook, View, laser_point

if TYPE_CHECKING:
    from bookbot_bt.perception.pose import BookPose

#: How far the free space beside the last book of a board is assumed to reach (m).
OPEN_END_M = 0.08


@dataclass(frozen=True)
class Gap:
    """Free space on a board between two books (shelf y, left > right)."""

    y_left_m: float
    y_right_m: float

    @property
    def width_m(self) -> float:
        return self.y_left_m - self.y_right_m


def gap_at(books: Sequence[ShelfBook], y_m: float) -> Gap | None:
    """The free space around shelf y ``y_m`` between the listed books; None if a book is there."""
    for book in books:
        if book.y_right_m < y_m < book.y_left_m:
            return None
    left = [book.y_right_m for book in books if book.y_center_m > y_m]
    right = [book.y_left_m for book in books if book.y_center_m < y_m]
    return Gap(
        min(left) if left else y_m + OPEN_END_M,
        max(right) if right else y_m - OPEN_END_M,
    )


def slot_pose(view: View, y_center_m: float, width_m: float, spine_x_m: float) -> BookPose:
    """A pose-feature, in ``view``'s camera frame, of an upright book to be placed at
    shelf y ``y_center_m`` with its spine at shelf x ``spine_x_m``."""
    from bookbot_bt.perception.pose import BookPose

    T_camera_shelf = np.linalg.inv(view.T_shelf_camera)
    axis = view.T_shelf_camera @ laser_point(0.25, 0.0, (0.0, 0.0, 1.0), 0.0)
    z_m = float(axis[2])
    ys = []
    depth = []
    for y in (y_center_m + width_m / 2.0, y_center_m - width_m / 2.0):
        p = T_camera_shelf @ np.array([spine_x_m, y, z_m, 1.0])
        ys.append(float(p[1]))
        depth.append(float(p[0]))
    return BookPose(
        y_left=max(ys),
        y_right=min(ys),
        spine_x=0.5 * (depth[0] + depth[1]),
        lean=0.0,
        thickness=abs(ys[0] - ys[1]),
    )
