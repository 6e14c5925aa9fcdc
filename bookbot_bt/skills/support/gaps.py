"""Free space on a board: the gap a book can go back into, and the gaps beside a target."""

from __future__ import annotations

import math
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


#: Height of the laser line above the board where books are measured (m): the scan and
#: close-look poses put the camera 0.12 m up and the line crosses the spines about 0.11 m up.
LASER_HEIGHT_M = 0.11

#: The heights the finger plates occupy beside a book while they enter and hold it (m):
#: from the grasp height up to the top of the shortest books.
FINGER_HEIGHTS_M = (0.06, 0.21)


def side_gaps(
    target: ShelfBook, books: Sequence[ShelfBook], heights_m: Sequence[float] = FINGER_HEIGHTS_M
) -> tuple[float | None, float | None]:
    """The free space beside ``target`` on its left (+y) and right, from one view's books.

    Each gap is measured across the shelf, perpendicular to the target's faces (the finger
    plates are planned parallel to them), at the narrowest of ``heights_m``: a neighbour
    leaning another way than the target leaves a gap that narrows toward the top or the
    board. Measured within one view, the gaps are relative: the hand's displacement at the
    view's instant moves the target and its neighbours alike and cancels. None on a side
    where the view saw no book (the board's end, or the book beyond the image).
    """
    others = [b for b in books if b is not target and b.overlap_m(target) <= 0.0]
    lefts = [b for b in others if b.y_center_m > target.y_center_m]
    rights = [b for b in others if b.y_center_m < target.y_center_m]
    cos = math.cos(target.lean)

    def narrowest(near: ShelfBook, sign: float) -> float:
        # y of an edge at height z: its laser-line y plus (z - laser) tan(lean)
        gaps = []
        for z in heights_m:
            rise = z - LASER_HEIGHT_M
            if sign > 0:
                g = (near.y_right_m + rise * math.tan(near.lean)) - (
                    target.y_left_m + rise * math.tan(target.lean)
                )
            else:
                g = (target.y_right_m + rise * math.tan(target.lean)) - (
                    near.y_left_m + rise * math.tan(near.lean)
                )
            gaps.append(g * cos)
        return min(gaps)

    left = narrowest(min(lefts, key=lambda b: b.y_right_m), 1.0) if lefts else None
    right = narrowest(max(rights, key=lambda b: b.y_left_m), -1.0) if rights else None
    return left, right
