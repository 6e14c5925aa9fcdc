"""`locate_books`: from a laser frame (and its laser-off twin) to book pose-features.

The pipeline (issue 3): stripe per column on the distorted frame, its points undistorted
and triangulated on the laser plane, surfaces and spine faces by the paper's gap rules,
spine edges corrected for the rounded spine edges and inclination on the rectified
image's vertical edges (:mod:`bookbot_bt.perception.edges`), one :class:`BookPose` per
book, left to right. Method ``"paper"`` keeps the paper's boundaries and its
rotated-rectangle inclination as a baseline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face, spine_faces, split_surfaces
from bookbot_bt.perception.edges import fit_edges, join_unsupported, paper_edges, plane_z
from bookbot_bt.perception.frames_check import check_frame
from bookbot_bt.perception.fuse import resolve
from bookbot_bt.perception.inclination import HALF_ROWS, SKIP_ROWS
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.seams import ROWS_DOWN, find_seams
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.stripe import Stripe, extract_stripe

FloatArray = NDArray[np.float64]
METHODS = ("fit", "paper")
BORDER_PX = 4
STRIPE_BORDER_PX = 12
#: A stripe column counts when the laser frame exceeds the cover by this many grey levels.
MIN_CONTRAST = 20
#: Rows undistorted above and below the spines' stripe: the seams' lines and the edge
#: fits read no further.
BAND_ROWS = 96


@dataclass(frozen=True)
class Perception:
    """Everything one frame pair gave, for overlays and diagnostics.

    Attributes:
        books: the book poses, left to right.
        stripe: the stripe's centres on the frame it was found on.
        pixels: rectified (col, row) of the stripe points, sorted along y (N, 2).
        points: their 3-D points in C, sorted along y, descending (N, 3).
        faces: the spine faces among the points.
        edge_lines: per book, the rectified lines (col0, slope, row0) of its two edges.
    """

    books: tuple[BookPose, ...]
    stripe: Stripe
    pixels: FloatArray
    points: FloatArray
    faces: tuple[Face, ...]
    edge_lines: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = field(
        default=()
    )


def analyse(
    laser_image: Any,
    sensor: SensorModel,
    scene_image: Any = None,
    *,
    method: str = "fit",
    estimator: str = "cog",
    edge_radius_m: float | None = None,
    undistort_frames: bool = False,
) -> Perception:
    """The whole pipeline, keeping its intermediate results (see :func:`locate_books`)."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (expected one of {METHODS})")
    laser = check_frame(laser_image, sensor, "laser_image")
    plain = None if scene_image is None else check_frame(scene_image, sensor, "scene_image")
    edge_frame = plain if plain is not None else laser
    if undistort_frames:
        rect_laser = sensor.undistort(laser)
        stripe = extract_stripe(
            rect_laser,
            sensor.threshold,
            sensor.undistort(plain) if plain is not None else None,
            estimator=estimator,
        )
        pixels = np.column_stack([stripe.cols, stripe.rows])
    else:
        stripe = extract_stripe(laser, sensor.threshold, plain, estimator=estimator)
        pixels = sensor.undistort_pixels(np.column_stack([stripe.cols, stripe.rows]))
    points = sensor.triangulate(pixels)
    ok = np.isfinite(points[:, 0]) & (points[:, 0] > 0.03) & (points[:, 0] < 3.0)
    # a stripe too faint against its cover, or on a burnt-out cover, is no measurement
    usable = (stripe.contrast >= MIN_CONTRAST) & ~stripe.burnt
    dropped_cols = stripe.cols[~usable]
    dropped_burnt = stripe.burnt[~usable]
    ok &= usable
    order = np.argsort(-points[ok, 1], kind="stable")
    points, pixels = points[ok][order], pixels[ok][order]
    stripe_cols = stripe.cols[ok][order]
    pixels.setflags(write=False)
    points.setflags(write=False)
    faces = spine_faces(points, split_surfaces(points), merge=method == "fit")
    empty = Perception((), stripe, pixels, points, tuple(faces))
    if not faces:
        return empty

    # only the rows around the spines' stripe are undistorted (and differentiated)
    face_rows = np.concatenate([pixels[f.start : f.stop, 1] for f in faces])
    row0 = max(int(face_rows.min()) - BAND_ROWS, 0)
    row1 = min(int(face_rows.max()) + max(BAND_ROWS, ROWS_DOWN + 2) + 1, sensor.height)
    band = sensor.undistort_rows(edge_frame, row0, row1)
    grad: NDArray[np.float32] = np.zeros((sensor.height, sensor.width), np.float32)
    grad[row0:row1] = cv2.Sobel(band, cv2.CV_32F, 1, 0, ksize=3)
    if method == "fit":
        edges = fit_edges(points, faces, sensor, grad, edge_radius_m, rough=True)
        joined = join_unsupported(points, faces, edges)
        if len(joined) < len(faces):
            faces = joined
            edges = fit_edges(points, faces, sensor, grad, edge_radius_m, rough=True)
        seam_band = band.astype(np.float32)
        seam_band[~sensor.rectified_valid()[row0:row1]] = np.nan
        seams = find_seams(seam_band, row0, points, pixels, faces, edges.slope, sensor.fx)
        before = len(faces)
        faces, ends = resolve(points, faces, seams)
        edges = fit_edges(
            points,
            faces,
            sensor,
            grad,
            edge_radius_m,
            fixed_left=ends.fixed_left,
            fixed_right=ends.fixed_right,
            lines_from=edges if len(faces) == before else None,
        )
    else:
        edges = paper_edges(points, faces, sensor, grad)
        ends = resolve(points, faces, [])[1]
    n = len(faces)
    y_left, y_right, lean = edges.y_left, edges.y_right, edges.lean
    a_l, a_r = edges.anchors_left, edges.anchors_right
    # cut by the border: the stripe reaches it, or an edge lies within BORDER_PX of it
    # (the stripe often fades in the frame's corners: within STRIPE_BORDER_PX of the
    # border, more of the book may lie beyond its end)
    starts = np.array([f.start for f in faces])
    stops = np.array([f.stop for f in faces]) - 1
    edge_cols = sensor.distort_pixels(np.vstack([a_l, a_r]))[:, 0]
    stripe_ends = np.concatenate([stripe_cols[starts], stripe_cols[stops]])
    near = np.concatenate(
        [
            (edge_cols < BORDER_PX) | (edge_cols > sensor.width - 1 - BORDER_PX),
            (stripe_ends < STRIPE_BORDER_PX) | (stripe_ends > sensor.width - 1 - STRIPE_BORDER_PX),
        ]
    ) | ~np.isfinite(np.concatenate([edge_cols, stripe_ends]))
    cut_l = near[:n] | near[2 * n : 3 * n]
    cut_r = near[n : 2 * n] | near[3 * n :]
    rows_total = 2 * (HALF_ROWS - SKIP_ROWS)
    support_l = np.clip(edges.support_left / rows_total, 0.0, 1.0)
    support_r = np.clip(edges.support_right / rows_total, 0.0, 1.0)
    gap_l = np.array([k == "gap" for k in ends.kind_left])
    gap_r = np.array([k == "gap" for k in ends.kind_right])
    conf_l = np.where(gap_l, support_l if method == "fit" else 1.0, ends.confidence_left)
    conf_r = np.where(gap_r, support_r if method == "fit" else 1.0, ends.confidence_right)
    flags = []
    for i in range(n):
        lo, hi = stripe_cols[starts[i]], stripe_cols[stops[i]]
        near_face = (dropped_cols >= lo - 3) & (dropped_cols <= hi + 3)
        if not near_face.any():
            flags.append("ok")
        else:
            flags.append("saturated" if dropped_burnt[near_face].any() else "weak")
    books = []
    for i, face in enumerate(faces):
        y_mid = 0.5 * (y_left[i] + y_right[i])
        x_mid = face.depth_at(y_mid)
        mid_px = sensor.to_rectified(
            np.array(
                [[x_mid, y_mid, float(plane_z(sensor, np.array([x_mid]), np.array([y_mid]))[0])]]
            )
        )[0]
        books.append(
            BookPose(
                y_left=float(y_left[i]),
                y_right=float(y_right[i]),
                spine_x=float(x_mid),
                lean=float(lean[i]),
                thickness=float((y_left[i] - y_right[i]) * math.cos(float(lean[i]))),
                partial=bool(cut_l[i] or cut_r[i]),
                col_left=float(a_l[i, 0]),
                col_right=float(a_r[i, 0]),
                row=float(mid_px[1]),
                kind_left="border" if cut_l[i] else ends.kind_left[i],
                kind_right="border" if cut_r[i] else ends.kind_right[i],
                confidence_left=float(conf_l[i]),
                confidence_right=float(conf_r[i]),
                radius_left_m=float(edges.radius_left[i]),
                radius_right_m=float(edges.radius_right[i]),
                stripe=flags[i],
            )
        )
    return Perception(tuple(books), stripe, pixels, points, tuple(faces), edges.lines)


def locate_books(
    laser_image: Any,
    sensor: SensorModel,
    scene_image: Any = None,
    *,
    method: str = "fit",
    estimator: str = "cog",
    edge_radius_m: float | None = None,
    undistort_frames: bool = False,
) -> list[BookPose]:
    """The books whose spines the laser stripe crosses, left to right (SENSOR.md).

    Args:
        laser_image: 8-bit grey frame with the laser on, the sensor's size.
        sensor: the calibrated sensor.
        scene_image: the same view with the laser off (for edges), or None.
        method: "fit" (rounded-edge correction, edge line fits) or "paper" (the paper's
            boundaries and rotated-rectangle inclination).
        estimator: the stripe-centre estimator (see :mod:`bookbot_bt.perception.stripe`).
        edge_radius_m: None (default) estimates each edge's rounding from the stripe;
            a radius (m) assumes it for every edge instead.
        undistort_frames: undistort the frames before finding the stripe instead of
            undistorting the stripe's points (slower; compared in the benchmark).

    Returns:
        One :class:`BookPose` per spine face; books cut by the border are ``partial``.
        A frame with no stripe gives an empty list.

    Raises:
        PerceptionError: a frame is not an 8-bit grey image of the sensor's size.
    """
    result = analyse(
        laser_image,
        sensor,
        scene_image,
        method=method,
        estimator=estimator,
        edge_radius_m=edge_radius_m,
        undistort_frames=undistort_frames,
    )
    return list(result.books)
