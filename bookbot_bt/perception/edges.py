"""Spine edges and inclination of the spine faces (steps 5 and 6 of the pipeline).

Method ``"fit"``: the stripe fades on the rounded edge of a spine, so its last point lies
on the edge's arc, ``delta`` behind the face's depth line. For an arc of radius ``r`` that
point sits at angle ``phi`` with ``cos(phi) = 1 - delta / r``, and the true edge lies
``r (1 - sin(phi))`` further out (in the laser plane, stretched by ``1 / cos(lean)``).
The edges' lines in the image give the lean, corrected for the books' tilt toward the
camera (its pitch to the shelf), which the two parallel edges of each book reveal through
their vanishing point (the median over the frame's books); two neighbouring faces whose facing edges
have no straight image edge (fewer than ``MIN_EDGE_ROWS`` rows support a line) and one
depth line are one spine whose stripe a title broke, and are joined.
Method ``"paper"``: the paper's boundaries (the middle of a 2 to 5 mm gap, the stripe's
end beside an empty space) and its rotated-rectangle inclination.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import BOUNDARY_GAP_M, Face, fit_face
from bookbot_bt.perception.fit_cache import FitCache
from bookbot_bt.perception.inclination import EdgeFit, edge_signs, paper_edge_slopes
from bookbot_bt.perception.order_stats import clamp, median
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.spikes import across_lost

FloatArray = NDArray[np.float64]
Line = tuple[float, float, float]
PAPER_EDGE_THRESHOLD = 80.0
#: An image edge line needs this many of its 72 rows to be a spine's edge.
MIN_EDGE_ROWS = 50
#: The smallest tilt of the books toward the camera (e_x / e_z, about 1.2 degrees) worth
#: correcting for: below it the vanishing points' noise (about 0.01) would add more error.
MIN_TILT = 0.02
#: Books whose edge lines lie closer than this at the stripe (px, about 12 mm at 0.25 m)
#: give no tilt.
TILT_MIN_WIDTH_PX = 24.0
#: The widest stripe break (a title's dark letters) joined on image evidence, m.
JOIN_GAP_M = 0.03


@dataclass(frozen=True)
class Edges:
    """The edges of n spine faces at the laser line (m, rad) and in the image (px).

    Attributes:
        y_left, y_right: the edges' y in C.
        lean: each book's lean.
        anchors_left, anchors_right: rectified (col, row) of the edges at the stripe (n, 2).
        lines: per face, the rectified lines (col0, slope, row0) of its two edges.
        support_left, support_right: rows supporting each edge line ("fit" only).
        slope: each face's image slope d col / d row (rectified), from both edges.
        radius_left, radius_right: the edges' estimated rounding radii (m).
    """

    y_left: FloatArray
    y_right: FloatArray
    lean: FloatArray
    anchors_left: FloatArray
    anchors_right: FloatArray
    lines: tuple[tuple[Line, Line], ...]
    support_left: NDArray[np.int64]
    support_right: NDArray[np.int64]
    slope: FloatArray
    radius_left: FloatArray
    radius_right: FloatArray
    image_left: FloatArray | None = None
    image_right: FloatArray | None = None


def plane_z(sensor: SensorModel, x: FloatArray, y: FloatArray) -> FloatArray:
    """z of the laser plane at (x, y) in C."""
    n, d = sensor.laser_normal, sensor.laser_offset_m
    out: FloatArray = (d - n[0] * x - n[1] * y) / n[2]
    return out


def arc_correction(delta_m: FloatArray, radius_m: float) -> FloatArray:
    """How far beyond a stripe end at depth offset ``delta_m`` the true edge lies."""
    cos_phi = clamp(1.0 - delta_m / radius_m, 0.0, 1.0)
    out: FloatArray = radius_m * (1.0 - np.sqrt(1.0 - cos_phi**2))
    return out


def face_lines(faces: list[Face]) -> FloatArray:
    """The faces' depth lines as rows (x0_m, slope, y_mid_m); (n, 3)."""
    out: FloatArray = np.array([(f.x0_m, f.slope, f.y_mid_m) for f in faces], np.float64)
    return out.reshape(-1, 3)


def line_depths(lines: FloatArray, y: FloatArray) -> FloatArray:
    """The depth lines ``lines`` (:func:`face_lines`) at their own ``y`` (m)."""
    out: FloatArray = lines[:, 0] + lines[:, 1] * (np.asarray(y, np.float64) - lines[:, 2])
    return out


def depths(faces: list[Face], y: FloatArray) -> FloatArray:
    """Each face's depth line at its own ``y`` (m): :meth:`Face.depth_at` of every face at
    once (the same operations on each value)."""
    if len(faces) != len(y):
        raise ValueError(f"{len(faces)} faces but {len(y)} values of y")
    return line_depths(face_lines(faces), y)


def _edge_points(lines: FloatArray, sensor: SensorModel, y_edge: FloatArray) -> FloatArray:
    out: FloatArray = np.empty((len(lines), 3))
    x_edge = out[:, 0]
    x_edge[:] = line_depths(lines, y_edge)
    out[:, 1] = y_edge
    out[:, 2] = plane_z(sensor, x_edge, y_edge)
    return out


def edge_points(faces: list[Face], sensor: SensorModel, y_edge: FloatArray) -> FloatArray:
    """3-D points of the faces at ``y_edge`` on the laser line, in C; (n, 3)."""
    if len(faces) != len(y_edge):
        raise ValueError(f"{len(faces)} faces but {len(y_edge)} values of y")
    return _edge_points(face_lines(faces), sensor, y_edge)


def anchors(sensor: SensorModel, faces: list[Face], y_edge: FloatArray) -> FloatArray:
    """Rectified pixels of the faces' points at ``y_edge`` on the laser line; (n, 2)."""
    return sensor.to_rectified(edge_points(faces, sensor, y_edge))


def anchor_pair(
    sensor: SensorModel, faces: list[Face], y_left: FloatArray, y_right: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """:func:`anchors` of the faces' left and right edges (one pass for both)."""
    if len(faces) != len(y_left) or len(faces) != len(y_right):
        raise ValueError(f"{len(faces)} faces but {len(y_left)} and {len(y_right)} values of y")
    return _anchor_pair(face_lines(faces), sensor, y_left, y_right)


def _anchor_pair(
    lines: FloatArray, sensor: SensorModel, y_left: FloatArray, y_right: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """:func:`anchors` of both edges of the faces whose depth lines are ``lines``."""
    n = len(lines)
    both = sensor.to_rectified(
        np.vstack([_edge_points(lines, sensor, y_left), _edge_points(lines, sensor, y_right)])
    )
    return both[:n], both[n:]


def _ends(points: FloatArray, faces: list[Face]) -> tuple[FloatArray, ...]:
    ends = np.array([(f.start, f.stop - 1) for f in faces], np.intp).reshape(-1, 2)
    starts, stops = ends[:, 0], ends[:, 1]
    return points[starts, 1], points[stops, 1], points[starts, 0], points[stops, 0]


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of (m, 3) arrays: ``np.cross``'s values (the same products
    and differences) without its general-axis set-up, which costs it several times more."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _plane_normals(sensor: SensorModel, fits: EdgeFit, rows: FloatArray) -> FloatArray:
    """Normals of the planes through the camera centre and each edge's image line; (m, 3)."""
    top = np.column_stack([fits.col0 - 40 * fits.slope, rows - 40])
    bottom = np.column_stack([fits.col0 + 40 * fits.slope, rows + 40])
    out: FloatArray = _cross(sensor.rays(top), sensor.rays(bottom))
    return out


def frame_tilt(sensor: SensorModel, fits: EdgeFit, rows: FloatArray, n: int) -> float:
    """The books' axes' tilt toward the camera, e_x / e_z, common to the frame (the
    camera's pitch to the shelf): from the vanishing points of each book's two edges
    (parallel in space), the median over the books whose edges are both well supported;
    0 unless three books agree on a tilt clearly above the estimate's noise."""
    good = (fits.inliers[:n] >= MIN_EDGE_ROWS + 10) & (fits.inliers[n:] >= MIN_EDGE_ROWS + 10)
    # a thin book's two edges lie too close for their vanishing point to say anything
    good &= np.abs(fits.col0[n:] - fits.col0[:n]) >= TILT_MIN_WIDTH_PX
    if int(good.sum()) < 3:  # fewer than three books cannot agree on a tilt
        return 0.0
    both = np.concatenate([good, good])
    picked = EdgeFit(fits.slope[both], fits.col0[both], fits.inliers[both], fits.rms_px[both])
    m = _plane_normals(sensor, picked, rows[both])
    k = int(good.sum())
    axis = _cross(m[:k], m[k:])
    axis = axis[np.abs(axis[:, 2]) > 1e-12]
    if len(axis) == 0:
        return 0.0
    tilt = clamp(axis[:, 0] / axis[:, 2], -0.3, 0.3)
    if len(tilt) < 3:
        return 0.0
    middle = float(median(tilt))
    spread = 1.25 * float(median(np.abs(tilt - middle))) / math.sqrt(len(tilt))
    # only a tilt clearly above the estimate's own noise is worth correcting for
    return middle if abs(middle) > 2.0 * spread + MIN_TILT else 0.0


def tan_leans(
    sensor: SensorModel, slopes: FloatArray, points: FloatArray, tilt: float
) -> FloatArray:
    """tan(lean) of edges with image slopes d col / d row through 3-D points (m, 3) in C,
    for books whose axis (e_x, e_y, e_z) has e_x / e_z = ``tilt``: from the projection
    k = (fx / fy) (e_y x - y e_x) / (e_z x - z e_x); with tilt 0, SENSOR.md's tan(a) fy / fx."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    k = slopes * sensor.fy / sensor.fx
    out: FloatArray = k * (1.0 - z * tilt / x) + y * tilt / x
    return out


def combine_slopes(fits: EdgeFit, n: int, slopes: FloatArray | None = None) -> FloatArray:
    """One value per book from its left (first n) and right (last n) edges' ``slopes``
    (default: the image slopes), weighted by the lines' support."""
    both = fits.slope if slopes is None else slopes
    k_l, k_r = both[:n], both[n:]
    weight = fits.weight
    w_l, w_r = weight[:n], weight[n:]
    agree = np.abs(np.arctan(k_l) - np.arctan(k_r)) < math.radians(3.0)
    mean = (w_l * k_l + w_r * k_r) / np.maximum(w_l + w_r, 1e-12)
    best = np.where(w_l >= w_r, k_l, k_r)
    out: FloatArray = np.where(agree, mean, best)
    return out


def _offsets(
    points: FloatArray,
    faces: list[Face],
    lean: FloatArray,
    edge_radius_m: float | None,
    d_l: FloatArray,
    d_r: FloatArray,
    cache: FitCache,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """How far beyond each face's end points its true edges lie (m, outward), and the
    edges' radii: estimated from the arcs (:mod:`rounding`), or from a given radius."""
    if edge_radius_m is not None:
        stretch = 1.0 / np.maximum(np.cos(lean), 0.3)
        radius = np.full(len(faces), edge_radius_m)
        return (
            arc_correction(d_l, edge_radius_m) * stretch,
            arc_correction(d_r, edge_radius_m) * stretch,
            radius,
            radius.copy(),
        )
    left, right = cache.rounding(points, faces, lean)
    return left.offset_m, right.offset_m, left.radius_m, right.radius_m


def fit_edges(
    points: FloatArray,
    faces: list[Face],
    sensor: SensorModel,
    grad: NDArray[np.float32],
    edge_radius_m: float | None = None,
    *,
    fixed_left: FloatArray | None = None,
    fixed_right: FloatArray | None = None,
    rough: bool = False,
    lines_from: Edges | None = None,
    cache: FitCache | None = None,
) -> Edges:
    """Corrected edges and edge-line leans of the faces (method "fit").

    ``fixed_left`` / ``fixed_right`` (NaN where free) give edges already measured (a
    seam seen in the image): those ends take that y and get no rounding correction.
    ``rough`` skips the second rounding fit (with the leans): enough for the lines'
    slopes and support, which the seams and the joining of broken stripes use.
    ``lines_from`` (edges of the same faces) reuses their lines and leans: only the edges'
    places are fitted again. ``cache`` (one per frame pair) reuses the edge-line and
    rounding fits of earlier calls on the same frame pair.
    """
    cache = FitCache() if cache is None else cache
    if lines_from is not None and len(lines_from.lean) == len(faces):
        return _place(
            points, faces, sensor, edge_radius_m, lines_from, fixed_left, fixed_right, cache
        )
    n = len(faces)
    fl = face_lines(faces)
    y_l, y_r, x_l, x_r = _ends(points, faces)
    d_l, d_r = x_l - line_depths(fl, y_l), x_r - line_depths(fl, y_r)
    fix_l = np.full(n, np.nan) if fixed_left is None else np.asarray(fixed_left, np.float64)
    fix_r = np.full(n, np.nan) if fixed_right is None else np.asarray(fixed_right, np.float64)
    upright = np.zeros(n)
    off_l, off_r, _, _ = _offsets(points, faces, upright, edge_radius_m, d_l, d_r, cache)
    first_l = np.where(np.isnan(fix_l), y_l + off_l, fix_l)
    first_r = np.where(np.isnan(fix_r), y_r - off_r, fix_r)
    # the faces' points at the first edges, and their pixels (the lines' anchors)
    points_3d = np.vstack([_edge_points(fl, sensor, first_l), _edge_points(fl, sensor, first_r)])
    a_both = sensor.to_rectified(points_3d)
    anchor_cols = a_both[:, 0].copy()
    anchor_rows = a_both[:, 1].copy()
    signs = edge_signs(grad, anchor_cols, anchor_rows, np.concatenate([np.ones(n), -np.ones(n)]))
    fits = cache.edge_slopes(grad, anchor_cols, anchor_rows, signs)
    rows = anchor_rows
    tilt = frame_tilt(sensor, fits, rows, n)
    lean = np.arctan(combine_slopes(fits, n, tan_leans(sensor, fits.slope, points_3d, tilt)))
    img = sensor.triangulate(np.column_stack([fits.col0, rows]))[:, 1]
    if rough:
        rad_l, rad_r = np.zeros(n), np.zeros(n)
    else:
        off_l, off_r, rad_l, rad_r = _offsets(points, faces, lean, edge_radius_m, d_l, d_r, cache)
    y_left = np.where(np.isnan(fix_l), y_l + off_l, fix_l)
    y_right = np.where(np.isnan(fix_r), y_r - off_r, fix_r)
    for i in range(n - 1):  # corrected neighbours must not overlap
        if y_right[i] < y_left[i + 1]:
            y_right[i] = y_left[i + 1] = 0.5 * (y_right[i] + y_left[i + 1])
    col0, slope, row0 = fits.col0.tolist(), fits.slope.tolist(), anchor_rows.tolist()
    lines = tuple(
        ((col0[i], slope[i], row0[i]), (col0[n + i], slope[n + i], row0[n + i])) for i in range(n)
    )
    at_l, at_r = _anchor_pair(fl, sensor, y_left, y_right)
    return Edges(
        y_left,
        y_right,
        lean,
        at_l,
        at_r,
        lines,
        fits.inliers[:n],
        fits.inliers[n:],
        combine_slopes(fits, n),
        rad_l,
        rad_r,
        img[:n],
        img[n:],
    )


def _place(
    points: FloatArray,
    faces: list[Face],
    sensor: SensorModel,
    edge_radius_m: float | None,
    lines: Edges,
    fixed_left: FloatArray | None,
    fixed_right: FloatArray | None,
    cache: FitCache,
) -> Edges:
    """The edges of faces whose lines and leans are known (``lines``)."""
    n = len(faces)
    fl = face_lines(faces)
    y_l, y_r, x_l, x_r = _ends(points, faces)
    d_l, d_r = x_l - line_depths(fl, y_l), x_r - line_depths(fl, y_r)
    fix_l = np.full(n, np.nan) if fixed_left is None else np.asarray(fixed_left, np.float64)
    fix_r = np.full(n, np.nan) if fixed_right is None else np.asarray(fixed_right, np.float64)
    off_l, off_r, rad_l, rad_r = _offsets(points, faces, lines.lean, edge_radius_m, d_l, d_r, cache)
    y_left = np.where(np.isnan(fix_l), y_l + off_l, fix_l)
    y_right = np.where(np.isnan(fix_r), y_r - off_r, fix_r)
    for i in range(n - 1):  # corrected neighbours must not overlap
        if y_right[i] < y_left[i + 1]:
            y_right[i] = y_left[i + 1] = 0.5 * (y_right[i] + y_left[i + 1])
    at_l, at_r = _anchor_pair(fl, sensor, y_left, y_right)
    return Edges(
        y_left,
        y_right,
        lines.lean,
        at_l,
        at_r,
        lines.lines,
        lines.support_left,
        lines.support_right,
        lines.slope,
        rad_l,
        rad_r,
        lines.image_left,
        lines.image_right,
    )


def join_unsupported(
    points: FloatArray,
    faces: list[Face],
    edges: Edges,
    cols: FloatArray | None = None,
    lost: FloatArray | None = None,
) -> list[Face]:
    """Join neighbours whose facing edges have no image edge line and one depth line, or
    (given the points' image ``cols`` and the ``lost`` columns: a burnt-out cover's, a
    ghost's) whose break is only lost columns (:func:`spikes.across_lost`)."""
    lost_set = set() if lost is None else {round(float(c)) for c in lost}
    out = [faces[0]]
    support_right = int(edges.support_right[0])
    for i in range(1, len(faces)):
        left, right = out[-1], faces[i]
        y_a, y_b = points[left.stop - 1, 1], points[right.start, 1]
        weak = max(support_right, edges.support_left[i]) < MIN_EDGE_ROWS
        between = points[left.stop : right.start]
        clear = not len(between) or bool(
            np.all(np.abs(between[:, 0] - left.depth_at(y_a)) < 0.0015)
        )
        one_line = abs(left.depth_at(y_b) - right.depth_at(y_b)) < 0.0015
        unmeasured = cols is not None and across_lost(points, cols, left, right, lost_set)
        if weak and ((clear and one_line and y_a - y_b < JOIN_GAP_M) or unmeasured):
            out[-1] = fit_face(points, left.start, right.stop)
        else:
            out.append(right)
        support_right = int(edges.support_right[i])
    return out


def paper_edges(
    points: FloatArray, faces: list[Face], sensor: SensorModel, grad: NDArray[np.float32]
) -> Edges:
    """The paper's boundaries and rotated-rectangle leans of the faces."""
    n = len(faces)
    y_l, y_r, x_l, x_r = _ends(points, faces)
    y_l, y_r = y_l.copy(), y_r.copy()
    for i in range(n - 1):  # the middle of a gap of up to 5 mm between neighbours
        if y_r[i] - y_l[i + 1] <= BOUNDARY_GAP_M and abs(x_r[i] - x_l[i + 1]) < 0.01:
            y_r[i] = y_l[i + 1] = 0.5 * (y_r[i] + y_l[i + 1])
    a_l, a_r = anchors(sensor, faces, y_l), anchors(sensor, faces, y_r)
    binary = (np.abs(grad) > PAPER_EDGE_THRESHOLD).astype(np.uint8)
    k, support = paper_edge_slopes(
        binary, np.concatenate([a_l[:, 0], a_r[:, 0]]), np.concatenate([a_l[:, 1], a_r[:, 1]])
    )
    # a book's two boundaries: their mean, or the better supported when they disagree
    agree = np.abs(np.arctan(k[:n]) - np.arctan(k[n:])) < math.radians(3.0)
    better = np.where(support[:n] >= support[n:], k[:n], k[n:])
    lean = np.arctan(np.where(agree, 0.5 * (k[:n] + k[n:]), better) * sensor.fy / sensor.fx)
    lines = tuple(
        (
            (float(a_l[i, 0]), float(k[i]), float(a_l[i, 1])),
            (float(a_r[i, 0]), float(k[n + i]), float(a_r[i, 1])),
        )
        for i in range(n)
    )
    none = np.zeros(n, np.int64)
    slope = np.tan(lean) * sensor.fx / sensor.fy
    zero = np.zeros(n)
    return Edges(y_l, y_r, lean, a_l, a_r, lines, none, none.copy(), slope, zero, zero.copy())
