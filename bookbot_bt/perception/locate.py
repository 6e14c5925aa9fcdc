"""`locate_books`: from a laser frame (and its laser-off twin) to book pose-features.

The pipeline (issue 3): stripe per column on the distorted frame, its points undistorted
and triangulated on the laser plane, surfaces and spine faces by the paper's gap rules,
spine edges corrected for the rounded spine edges and inclination on the rectified
image's vertical edges (:mod:`bookbot_bt.perception.edges`), one :class:`BookPose` per
book, left to right. Method ``"paper"`` keeps the paper's boundaries and its
rotated-rectangle inclination as a baseline.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.border import edge_seen
from bookbot_bt.perception.boundaries import DEPTH_STEP_M, Face, spine_faces, split_surfaces
from bookbot_bt.perception.edges import (
    MIN_EDGE_ROWS,
    Edges,
    anchor_pair,
    fit_edges,
    join_unsupported,
    paper_edges,
    plane_z,
)
from bookbot_bt.perception.ends import abrupt_ends, ends_seen, faint_edges, sharp_edges
from bookbot_bt.perception.fit_cache import FitCache
from bookbot_bt.perception.frames_check import check_frame
from bookbot_bt.perception.fuse import resolve
from bookbot_bt.perception.inclination import HALF_ROWS, SKIP_ROWS
from bookbot_bt.perception.order_stats import clamp, median
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.seams import ROWS_DOWN, find_seams
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.spikes import in_front_spikes
from bookbot_bt.perception.stripe import MIN_CONTRAST, Stripe, extract_stripe

FloatArray = NDArray[np.float64]
METHODS = ("fit", "paper")
BORDER_PX = 4
STRIPE_BORDER_PX = 12
#: Rows undistorted above and below the spines' stripe: the seams' lines and the edge
#: fits read no further.
BAND_ROWS = 96
#: No book is thinner (the thinnest are about 6 mm).
MIN_THICKNESS_M = 0.003
#: A seam or a groove this close to the border does not show the book whole.
SEEN_BORDER_PX = 7
#: Method "fit" takes spine faces down to this width (m) where they stand apart from
#: their neighbours (a thin book's rounded edges leave 3 to 5 mm of its stripe).
NARROW_FACE_M = 0.003
#: Columns searched for seams beyond each side of the rectified frame (px): barrel
#: distortion pulls up to about 20 of the frame's border columns outside it.
SEAM_PAD_PX = 24
#: Supported edge lines needed to take the row's slope from them.
ROW_EDGES = 1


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


def surface_order(points: FloatArray, pixels: FloatArray) -> NDArray[np.intp]:
    """The order of the stripe's points: along y within each run of image columns that
    lies at one depth, the runs left to right in the image. Sorting all points along y
    would interleave a far surface (the back wall through a wide gap, whose y at twice the
    depth is twice as far out) with the spines in front of it and cut them to pieces."""
    by_col = np.argsort(pixels[:, 0], kind="stable")
    x = points[by_col, 0]
    cuts = np.nonzero(np.abs(np.diff(x)) >= DEPTH_STEP_M)[0] + 1
    runs = np.zeros(len(x), np.intp)
    runs[cuts] = 1
    run_id = np.cumsum(runs)
    # within a run, along y descending (ties keep the column order)
    order = np.lexsort((-points[by_col, 1], run_id))
    out: NDArray[np.intp] = by_col[order]
    return out


def row_slope(edges: Edges) -> float:
    """The image slope (d col / d row) of the row's books: the median over the frame's
    edge lines that have MIN_EDGE_ROWS supporting rows (books in a row stand mostly
    parallel); 0 (upright, as most books stand) when there are fewer than ROW_EDGES of
    them: a face's own slope then comes from edge lines the image does not support (a
    row of flush books running past both borders gave 0.75, 37 degrees, for upright
    books), and its seams are searched at the upright slope too."""
    slopes = [
        line[1]
        for pair, support in zip(
            edges.lines, zip(edges.support_left, edges.support_right, strict=True), strict=True
        )
        for line, rows in zip(pair, support, strict=True)
        if rows >= MIN_EDGE_ROWS
    ]
    if len(slopes) < ROW_EDGES:
        return 0.0
    return float(median(np.array(slopes)))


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
    strong = stripe.contrast >= MIN_CONTRAST
    if len(stripe.faint):
        strong |= stripe.faint
    usable = strong & ~stripe.burnt
    dropped_cols = stripe.cols[~usable]
    dropped_burnt = stripe.burnt[~usable]
    ok &= usable
    # a ghost's few columns in front of the stripe on both sides: no book is that thin
    kept = np.nonzero(ok)[0]
    spikes = kept[in_front_spikes(stripe.cols[kept], points[kept])]
    ok[spikes] = False
    # columns that measure nothing (no gap between books there): a ghost's, a burnt cover's
    lost_cols = np.concatenate([stripe.cols[spikes], dropped_cols[dropped_burnt]])
    order = surface_order(points[ok], pixels[ok])
    points, pixels = points[ok][order], pixels[ok][order]
    stripe_cols = stripe.cols[ok][order]
    faint_pts = stripe.faint[ok][order] if len(stripe.faint) else np.zeros(len(points), bool)
    snr_pts = stripe.snr[ok][order] if len(stripe.snr) else np.zeros(len(points))
    contrast_pts = stripe.contrast[ok][order] if len(stripe.contrast) else np.zeros(len(points))
    pixels.setflags(write=False)
    points.setflags(write=False)
    fit = method == "fit"
    narrow = NARROW_FACE_M if fit else None
    faces = spine_faces(points, split_surfaces(points), merge=fit, narrow_m=narrow)
    empty = Perception((), stripe, pixels, points, tuple(faces))
    if not faces:
        return empty

    # only the rows around the spines' stripe are undistorted (and differentiated)
    face_rows = np.concatenate([pixels[f.start : f.stop, 1] for f in faces])
    row0 = max(int(face_rows.min()) - BAND_ROWS, 0)
    row1 = min(int(face_rows.max()) + max(BAND_ROWS, ROWS_DOWN + 2) + 1, sensor.height)
    band = sensor.undistort_rows(edge_frame, row0, row1)
    grad: NDArray[np.float32] = np.empty((sensor.height, sensor.width), np.float32)
    grad[:row0] = 0.0
    grad[row1:] = 0.0
    # the Sobel pass writes the band's rows in place (no copy of its result)
    band_grad = grad[row0:row1]
    if not np.may_share_memory(cv2.Sobel(band, cv2.CV_32F, 1, 0, dst=band_grad, ksize=3), grad):
        band_grad[...] = cv2.Sobel(band, cv2.CV_32F, 1, 0, ksize=3)
    if method == "fit":
        cache = FitCache()  # this frame pair's edge-line and rounding fits, reused
        edges = fit_edges(points, faces, sensor, grad, edge_radius_m, rough=True, cache=cache)
        joined = join_unsupported(points, faces, edges, stripe_cols, lost_cols)
        if len(joined) < len(faces):
            faces = joined
            edges = fit_edges(points, faces, sensor, grad, edge_radius_m, rough=True, cache=cache)
        seam_band = band.astype(np.float32)
        seam_band[~sensor.rectified_valid()[row0:row1]] = np.nan
        # the border columns that barrel distortion pulls outside the rectified frame:
        # a seam ending a book a few pixels inside the border lies there
        left_strip, right_strip = sensor.undistort_border_columns(
            edge_frame, row0, row1, SEAM_PAD_PX
        )
        seam_band = np.hstack([left_strip, seam_band, right_strip])
        seams = find_seams(
            seam_band,
            row0,
            points,
            pixels + np.array([SEAM_PAD_PX, 0.0]),
            faces,
            edges.slope,
            sensor.fx,
            row_slope(edges),
            (edges.radius_left, edges.radius_right),
        )
        seams = [dataclasses.replace(seam, col=seam.col - SEAM_PAD_PX) for seam in seams]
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
            cache=cache,
        )
    else:
        edges = paper_edges(points, faces, sensor, grad)
        ends = resolve(points, faces, [])[1]
    n = len(faces)
    y_left, y_right, lean = edges.y_left, edges.y_right, edges.lean
    a_l, a_r = edges.anchors_left, edges.anchors_right
    # a face is faint when most of its points are (the share as the points' mean takes it)
    bounds = np.array([(f.start, f.stop) for f in faces], np.intp)
    faint_count = np.concatenate([[0], np.cumsum(faint_pts, dtype=np.intp)])
    faint_share = (faint_count[bounds[:, 1]] - faint_count[bounds[:, 0]]) / (
        bounds[:, 1] - bounds[:, 0]
    )
    faint_face = faint_share > 0.5
    gap_l = np.array([k == "gap" for k in ends.kind_left])
    gap_r = np.array([k == "gap" for k in ends.kind_right])
    if method == "fit":
        # a sharp end (no arc found): halfway to the image edge line where it crosses the stripe
        y_left, y_right = sharp_edges(edges, ~faint_face & gap_l, ~faint_face & gap_r)
    if method == "fit" and faint_face.any():
        y_left, y_right = faint_edges(
            edges, faint_face & gap_l, faint_face & gap_r, y_left, y_right
        )
    a_l, a_r = anchor_pair(sensor, faces, y_left, y_right)
    # cut by the border: the stripe reaches it, or an edge lies within BORDER_PX of it
    # (the stripe often fades in the frame's corners: within STRIPE_BORDER_PX of the
    # border, more of the book may lie beyond its end)
    starts = np.array([f.start for f in faces])
    stops = np.array([f.stop for f in faces]) - 1
    edge_px = sensor.distort_pixels(np.vstack([a_l, a_r]))  # distorted (col, row), (2n, 2)
    edge_cols = edge_px[:, 0]
    stripe_ends = np.concatenate([stripe_cols[starts], stripe_cols[stops]])
    faded = (stripe_ends < STRIPE_BORDER_PX) | (stripe_ends > sensor.width - 1 - STRIPE_BORDER_PX)
    # a stripe end that the stripe is seen past (on another surface) is the face's end,
    # wherever it lies inside the border: the evidence decides, not a margin
    inside = (edge_cols >= BORDER_PX) & (edge_cols <= sensor.width - 1 - BORDER_PX)
    faded &= ~(np.concatenate(ends_seen(points, stripe_cols, faces, ends)) & inside)
    if method == "fit":
        # or the stripe ends abruptly and the laser-off frame shows the book's edge there
        # (a stripe fading in the corner does neither; edge_step needs the columns beyond
        # the edge in the frame)
        for k in map(int, np.nonzero(faded[: 2 * n] & inside)[0]):
            i, left = k % n, k < n
            face = faces[i]
            if edge_seen(
                edge_frame,
                float(edge_px[k, 0]),
                float(edge_px[k, 1]),
                float(edges.slope[i]),
                1 if left else -1,
                contrast_pts[face.start : face.stop],
            ):
                faded[k] = False
    at_border = ~inside
    # a seam or a groove within SEEN_BORDER_PX of the border may be the frame's own border
    # (a step in every stretch) or lie a few pixels inside the book's edge: the book is
    # not taken as whole
    clear = (edge_cols >= SEEN_BORDER_PX) & (edge_cols <= sensor.width - 1 - SEEN_BORDER_PX)
    fixed = np.array([k != "gap" for k in (*ends.kind_left, *ends.kind_right)], bool)
    at_border |= fixed & ~clear
    near = np.concatenate([at_border, faded]) | ~np.isfinite(
        np.concatenate([edge_cols, stripe_ends])
    )
    cut_l = near[:n] | near[2 * n : 3 * n]
    cut_r = near[n : 2 * n] | near[3 * n :]
    rows_total = 2 * (HALF_ROWS - SKIP_ROWS)
    support_l = clamp(edges.support_left / rows_total, 0.0, 1.0)
    support_r = clamp(edges.support_right / rows_total, 0.0, 1.0)
    conf_l = np.where(gap_l, support_l if method == "fit" else 1.0, ends.confidence_left)
    conf_r = np.where(gap_r, support_r if method == "fit" else 1.0, ends.confidence_right)
    flags = []
    # a sliver (a seam next to a face's end) or an inverted span is no book
    keep = (y_left - y_right) * np.cos(lean) >= MIN_THICKNESS_M
    for i in range(n):
        lo, hi = stripe_cols[starts[i]], stripe_cols[stops[i]]
        near_face = (dropped_cols >= lo - 3) & (dropped_cols <= hi + 3)
        if faint_face[i]:
            # a faint stripe fades out on a rounded edge before the edge: its ends are
            # measured only where the image shows the edge (or a seam or groove is there)
            abrupt = abrupt_ends(snr_pts[faces[i].start : faces[i].stop])
            seen = [
                not gap or support >= MIN_EDGE_ROWS or sharp
                for gap, support, sharp in (
                    (gap_l[i], edges.support_left[i], abrupt[0]),
                    (gap_r[i], edges.support_right[i], abrupt[1]),
                )
            ]
            keep[i] &= all(seen) or method != "fit"
            flags.append("weak")
        elif not near_face.any():
            flags.append("ok")
        else:
            flags.append("saturated" if dropped_burnt[near_face].any() else "weak")
    y_mids = 0.5 * (y_left + y_right)
    x_mids = np.array([face.depth_at(float(y)) for face, y in zip(faces, y_mids, strict=True)])
    mid_rows = sensor.to_rectified(
        np.column_stack([x_mids, y_mids, plane_z(sensor, x_mids, y_mids)])
    )[:, 1]
    books = []
    # the per-book values as Python floats once (no numpy scalar per field and book)
    yl, yr, ln, xm, rw = (v.tolist() for v in (y_left, y_right, lean, x_mids, mid_rows))
    cl, cr, kl, kr = a_l[:, 0].tolist(), a_r[:, 0].tolist(), conf_l.tolist(), conf_r.tolist()
    rl, rr = edges.radius_left.tolist(), edges.radius_right.tolist()
    border_l, border_r = cut_l.tolist(), cut_r.tolist()
    for i in np.nonzero(keep)[0].tolist():
        books.append(
            BookPose(
                y_left=yl[i],
                y_right=yr[i],
                spine_x=xm[i],
                lean=ln[i],
                thickness=(yl[i] - yr[i]) * math.cos(ln[i]),
                partial=border_l[i] or border_r[i],
                col_left=cl[i],
                col_right=cr[i],
                row=rw[i],
                kind_left="border" if border_l[i] else ends.kind_left[i],
                kind_right="border" if border_r[i] else ends.kind_right[i],
                confidence_left=kl[i],
                confidence_right=kr[i],
                radius_left_m=rl[i],
                radius_right_m=rr[i],
                stripe=flags[i],
            )
        )
    lines = tuple(edges.lines[i] for i in np.nonzero(keep)[0])
    return Perception(tuple(books), stripe, pixels, points, tuple(faces), lines)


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
