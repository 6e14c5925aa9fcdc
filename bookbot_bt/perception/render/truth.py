"""`ground_truth`: the pose-features (SENSOR.md) of the books a rendered view shows."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.perception.render.raycast import occluded
from bookbot_bt.perception.render.scene import ShelfScene, invert
from bookbot_bt.perception.sensor import SensorModel


@dataclass(frozen=True)
class BookTruth:
    """The true pose-feature of one book, in the camera frame C (m, rad).

    Attributes:
        index: the book's index in ``scene.books``.
        y_left, y_right, spine_x, lean, thickness: as in :class:`BookPose`, from the
            box's true (unrounded) spine edges where they cross the laser plane.
        col_left, col_right: distorted image columns of those two crossings (px).
        row: distorted image row of the spine's middle at the laser plane (px).
        left_visible, right_visible: the edge is not hidden from the camera by another book.
        partial: an edge crossing falls outside the image.
    """

    index: int
    y_left: float
    y_right: float
    spine_x: float
    lean: float
    thickness: float
    col_left: float
    col_right: float
    row: float
    left_visible: bool
    right_visible: bool
    partial: bool


def _crossing(p0: np.ndarray, direction: np.ndarray, n: np.ndarray, d: float) -> np.ndarray | None:
    denom = float(n @ direction)
    if abs(denom) < 1e-12:
        return None
    out: np.ndarray = p0 + (d - float(n @ p0)) / denom * direction
    return out


def ground_truth(
    scene: ShelfScene, T_shelf_camera: Any, sensor: SensorModel, *, margin_px: float = 4.0
) -> list[BookTruth]:
    """Every book whose spine the laser line crosses inside the image, left to right.

    A book counts when the spine's middle at the laser line is in view and not hidden;
    it is ``partial`` when one of its edge crossings lies within ``margin_px`` of the
    border or outside the image (its rounded edge is then cut).
    """
    T = np.asarray(T_shelf_camera, dtype=np.float64)
    T_camera_shelf = invert(T)
    n, d = sensor.laser_normal, sensor.laser_offset_m
    out: list[BookTruth] = []
    for index, book in enumerate(scene.books):
        T_cb = T_camera_shelf @ book.T_shelf_book
        R, p = T_cb[:3, :3], T_cb[:3, 3]
        up = R[:, 2]
        half = book.thickness_m / 2
        points = []
        for y_b in (half, 0.0, -half):
            q = _crossing(p + R[:, 1] * y_b, up, n, d)
            points.append(q)
        if any(q is None for q in points):
            continue
        left, mid, right = (np.asarray(q) for q in points)
        z_of = [float(np.linalg.solve(R, q - p)[2]) for q in (left, mid, right)]
        if not all(0.0 < z < book.height_m for z in z_of) or min(left[0], mid[0], right[0]) <= 0:
            continue
        pix = sensor.project(np.stack([left, mid, right]))
        w, h = sensor.width, sensor.height
        inside = [
            margin_px <= c <= w - 1 - margin_px and margin_px <= r <= h - 1 - margin_px
            for c, r in pix
        ]
        if not inside[1]:
            continue
        # hidden: another book meets the camera's ray before the edge (1 mm inside it)
        probe = np.stack([left - R[:, 1] * 0.001 - R[:, 0] * 0.0, mid, right + R[:, 1] * 0.001])
        probe_S = (T[:3, :3] @ probe.T).T + T[:3, 3]
        hidden = occluded(scene.books, T[:3, 3], probe_S, skip=index)
        if hidden[1]:
            continue
        if left[1] < right[1]:  # the book is seen from behind or mirrored: not a spine view
            continue
        lean = math.atan2(up[1], up[2])
        out.append(
            BookTruth(
                index=index,
                y_left=float(left[1]),
                y_right=float(right[1]),
                spine_x=float(mid[0]),
                lean=lean,
                thickness=book.thickness_m,
                col_left=float(pix[0, 0]),
                col_right=float(pix[2, 0]),
                row=float(pix[1, 1]),
                left_visible=bool(not hidden[0]),
                right_visible=bool(not hidden[2]),
                partial=not (inside[0] and inside[2]),
            )
        )
    out.sort(key=lambda truth: -truth.y_left)
    return out
