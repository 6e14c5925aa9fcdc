"""`locate_books`: from a laser frame (and its laser-off twin) to book pose-features.

The pipeline (issue 3): stripe per column on the distorted frame, its points undistorted
and triangulated on the laser plane, surfaces and spine faces by the paper's gap rules,
spine edges corrected for the rounded spine edges, inclination on the rectified image's
vertical edges, one :class:`BookPose` per book, left to right.

The rounded-edge correction (method ``"fit"``): the stripe fades on the rounded edge of
a spine, so its last point lies on the edge's arc, ``delta`` behind the face's depth
line. For an arc of radius ``r`` that point sits at angle ``phi`` with
``cos(phi) = 1 - delta / r``, and the true edge lies ``r (1 - sin(phi))`` further out (in
the laser plane, stretched by ``1 / cos(lean)``). Method ``"paper"`` keeps the paper's
boundaries (the middle of a 2 to 5 mm gap, the stripe's end beside an empty space) and
its rotated-rectangle inclination.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import (
    BOUNDARY_GAP_M,
    Face,
    spine_faces,
    split_surfaces,
)
from bookbot_bt.perception.frames_check import check_frame
from bookbot_bt.perception.inclination import EdgeFit, fit_edge_slopes, paper_edge_slopes
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.stripe import Stripe, extract_stripe

FloatArray = NDArray[np.float64]
METHODS = ("fit", "paper")
BORDER_PX = 4
PAPER_EDGE_THRESHOLD = 80.0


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


def _plane_z(sensor: SensorModel, x: FloatArray, y: FloatArray) -> FloatArray:
    n, d = sensor.laser_normal, sensor.laser_offset_m
    out: FloatArray = (d - n[0] * x - n[1] * y) / n[2]
    return out


def _arc_correction(delta_m: FloatArray, radius_m: float) -> FloatArray:
    """How far beyond a stripe end at depth offset ``delta_m`` the true edge lies."""
    cos_phi = np.clip(1.0 - delta_m / radius_m, 0.0, 1.0)
    out: FloatArray = radius_m * (1.0 - np.sqrt(1.0 - cos_phi**2))
    return out


def analyse(
    laser_image: Any,
    sensor: SensorModel,
    scene_image: Any = None,
    *,
    method: str = "fit",
    estimator: str = "cog",
    edge_radius_m: float = 0.003,
    undistort_frames: bool = False,
) -> Perception:
    """The whole pipeline, keeping its intermediate results (see :func:`locate_books`)."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (expected one of {METHODS})")
    laser = check_frame(laser_image, sensor, "laser_image")
    plain = None if scene_image is None else check_frame(scene_image, sensor, "scene_image")
    rect_scene = sensor.undistort(plain if plain is not None else laser)
    if undistort_frames:
        rect_laser = sensor.undistort(laser)
        stripe = extract_stripe(
            rect_laser,
            sensor.threshold,
            rect_scene if plain is not None else None,
            estimator=estimator,
        )
        pixels = np.column_stack([stripe.cols, stripe.rows])
    else:
        stripe = extract_stripe(laser, sensor.threshold, plain, estimator=estimator)
        pixels = sensor.undistort_pixels(np.column_stack([stripe.cols, stripe.rows]))
    points = sensor.triangulate(pixels)
    ok = np.isfinite(points[:, 0]) & (points[:, 0] > 0.03) & (points[:, 0] < 3.0)
    order = np.argsort(-points[ok, 1], kind="stable")
    points, pixels = points[ok][order], pixels[ok][order]
    stripe_cols = stripe.cols[ok][order]
    faces = spine_faces(points, split_surfaces(points), merge=method == "fit")
    empty = Perception((), stripe, pixels, points, tuple(faces))
    if not faces:
        return empty

    n = len(faces)
    starts = np.array([f.start for f in faces])
    stops = np.array([f.stop for f in faces]) - 1
    y_l, y_r = points[starts, 1], points[stops, 1]
    x_l, x_r = points[starts, 0], points[stops, 0]
    first_col, last_col = BORDER_PX, sensor.width - 1 - BORDER_PX
    cut_l = (stripe_cols[starts] < first_col) | (stripe_cols[starts] > last_col)
    cut_r = (stripe_cols[stops] < first_col) | (stripe_cols[stops] > last_col)
    if method == "fit":
        d_l = x_l - np.array([f.depth_at(y) for f, y in zip(faces, y_l, strict=True)])
        d_r = x_r - np.array([f.depth_at(y) for f, y in zip(faces, y_r, strict=True)])
        corr_l = _arc_correction(d_l, edge_radius_m)
        corr_r = _arc_correction(d_r, edge_radius_m)
    else:
        corr_l = corr_r = np.zeros(n)
        # the paper's boundaries: the middle of a gap of up to 5 mm between neighbours
        for i in range(n - 1):
            gap = y_r[i] - y_l[i + 1]
            if gap <= BOUNDARY_GAP_M and abs(x_r[i] - x_l[i + 1]) < 0.01:
                mid = 0.5 * (y_r[i] + y_l[i + 1])
                y_r[i] = y_l[i + 1] = mid

    def anchors(y_edge: FloatArray) -> FloatArray:
        x_edge = np.array([f.depth_at(y) for f, y in zip(faces, y_edge, strict=True)])
        pts = np.column_stack([x_edge, y_edge, _plane_z(sensor, x_edge, y_edge)])
        return sensor.to_rectified(pts)

    grad: NDArray[np.float32] = np.asarray(cv2.Sobel(rect_scene, cv2.CV_32F, 1, 0, ksize=3))
    ratio = sensor.fy / sensor.fx
    if method == "fit":
        a_l = anchors(y_l + corr_l)
        a_r = anchors(y_r - corr_r)
        fits = fit_edge_slopes(
            grad,
            np.concatenate([a_l[:, 0], a_r[:, 0]]),
            np.concatenate([a_l[:, 1], a_r[:, 1]]),
            np.concatenate([np.ones(n), -np.ones(n)]),
        )
        slopes = _combine(fits, n)
        lean = np.arctan(slopes * ratio)
        stretch = 1.0 / np.maximum(np.cos(lean), 0.3)
        y_left = y_l + corr_l * stretch
        y_right = y_r - corr_r * stretch
        for i in range(n - 1):  # corrected neighbours must not overlap
            if y_right[i] < y_left[i + 1]:
                y_right[i] = y_left[i + 1] = 0.5 * (y_right[i] + y_left[i + 1])
        lines = tuple(
            (
                (float(fits.col0[i]), float(fits.slope[i]), float(a_l[i, 1])),
                (float(fits.col0[n + i]), float(fits.slope[n + i]), float(a_r[i, 1])),
            )
            for i in range(n)
        )
    else:
        y_left, y_right = y_l, y_r
        a_l, a_r = anchors(y_left), anchors(y_right)
        binary = (np.abs(grad) > PAPER_EDGE_THRESHOLD).astype(np.uint8)
        k, support = paper_edge_slopes(
            binary, np.concatenate([a_l[:, 0], a_r[:, 0]]), np.concatenate([a_l[:, 1], a_r[:, 1]])
        )
        # a book's two boundaries: their mean, or the better supported when they disagree
        agree = np.abs(np.arctan(k[:n]) - np.arctan(k[n:])) < math.radians(3.0)
        better = np.where(support[:n] >= support[n:], k[:n], k[n:])
        lean = np.arctan(np.where(agree, 0.5 * (k[:n] + k[n:]), better) * ratio)
        lines = tuple(
            (
                (float(a_l[i, 0]), float(k[i]), float(a_l[i, 1])),
                (float(a_r[i, 0]), float(k[n + i]), float(a_r[i, 1])),
            )
            for i in range(n)
        )
    a_l, a_r = anchors(y_left), anchors(y_right)
    # cut by the border: the stripe reaches it, or an edge lies within BORDER_PX of it
    edge_cols = sensor.distort_pixels(np.vstack([a_l, a_r]))[:, 0]
    near = (edge_cols < BORDER_PX) | (edge_cols > sensor.width - 1 - BORDER_PX)
    near |= ~np.isfinite(edge_cols)
    cut_l |= near[:n]
    cut_r |= near[n:]
    books = []
    for i, face in enumerate(faces):
        y_mid = 0.5 * (y_left[i] + y_right[i])
        x_mid = face.depth_at(y_mid)
        mid_px = sensor.to_rectified(
            np.array(
                [[x_mid, y_mid, float(_plane_z(sensor, np.array([x_mid]), np.array([y_mid]))[0])]]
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
            )
        )
    return Perception(tuple(books), stripe, pixels, points, tuple(faces), lines)


def _combine(fits: EdgeFit, n: int) -> FloatArray:
    """One slope per book from its left (first n) and right (last n) edge lines."""
    k_l, k_r = fits.slope[:n], fits.slope[n:]
    w_l, w_r = fits.weight[:n], fits.weight[n:]
    agree = np.abs(np.arctan(k_l) - np.arctan(k_r)) < math.radians(3.0)
    mean = (w_l * k_l + w_r * k_r) / np.maximum(w_l + w_r, 1e-12)
    best = np.where(w_l >= w_r, k_l, k_r)
    out: FloatArray = np.where(agree, mean, best)
    return out


def locate_books(
    laser_image: Any,
    sensor: SensorModel,
    scene_image: Any = None,
    *,
    method: str = "fit",
    estimator: str = "cog",
    edge_radius_m: float = 0.003,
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
        edge_radius_m: the nominal radius of the spines' rounded edges.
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
