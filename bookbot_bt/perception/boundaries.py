"""Book boundaries from the stripe's 3-D points (paper 2.5, SENSOR.md's boundary rules).

The points, sorted along y (left to right in the image), are cut into surfaces: neighbours
closer than 2 mm in y and at a close depth lie on one surface; a groove in depth (two
touching books' rounded edges) also separates two surfaces. A spine face is a surface at
least ``min_width_m`` wide that faces the camera and is not far behind the nearest spines;
the rest (the back wall, the side faces of books seen through gaps) is not a spine.
Between neighbouring spine faces, a gap of 2 to 5 mm is one boundary at its middle, a gap
over 5 mm is empty space: each side is an edge of its own.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

SAME_SURFACE_M = 0.002
BOUNDARY_GAP_M = 0.005
DEPTH_STEP_M = 0.003
GROOVE_DEPTH_M = 0.0012
#: A surface turns a corner where its depth slope dx/dy changes by more than CORNER_TURN
#: within 2 mm, one side being flatter than CORNER_FLAT_SLOPE (a face toward the camera).
CORNER_TURN = 1.5
#: Faces up to MERGE_GAP_M apart are one spine when one depth line (within MERGE_DEPTH_M)
#: runs through both and neither facing end bends away by MERGE_BEND_M (no rounded edge).
MERGE_GAP_M = 0.012
MERGE_DEPTH_M = 0.0006
MERGE_BEND_M = 0.00035
CORNER_FLAT_SLOPE = 0.4
#: Faces narrower than ``min_width_m`` but at least ``narrow_m`` wide are spine faces
#: where they stand apart: no neighbouring face within TOUCH_GAP_M whose facing end point
#: lies within TOUCH_DEPTH_M in depth with no groove between (:func:`stands_apart`).
TOUCH_GAP_M = 0.0025
TOUCH_DEPTH_M = 0.0015
#: ... and lie no more than this in front of the wide faces' front (m): spines stand
#: within a few millimetres of each other, stray points lie anywhere.
NARROW_FRONT_M = 0.01
#: Steps, grooves and corners must also stand NOISE_SIGMAS out of the points' depth noise,
#: measured over NOISE_POINTS neighbours.
NOISE_SIGMAS = 4.0
NOISE_POINTS = 15
#: The corners' and grooves' search: the span either side (m), the least points searched.
CORNER_SPAN_M = 0.002
GROOVE_SPAN_M = 0.0045
CORNER_POINTS = 8
GROOVE_POINTS = 12
#: The surfaces' limits in the order their kernel reads them.
SURFACE_LIMITS = np.array(
    [
        CORNER_SPAN_M,
        CORNER_TURN,
        CORNER_FLAT_SLOPE,
        NOISE_SIGMAS,
        GROOVE_SPAN_M,
        GROOVE_DEPTH_M,
        GROOVE_POINTS,
        CORNER_POINTS,
        NOISE_POINTS // 2,
    ],
    np.float64,
)


@dataclass(frozen=True)
class Face:
    """One spine face: points ``start:stop`` of the sorted stripe and its fitted line.

    Attributes:
        start, stop: the face's slice of the y-sorted points.
        x0_m, slope: the face's depth line ``x = x0_m + slope * (y - y_mid_m)``.
        y_mid_m: the reference y of the line (the face's middle).
    """

    start: int
    stop: int
    x0_m: float
    slope: float
    y_mid_m: float

    def depth_at(self, y_m: float) -> float:
        """Depth (m) of the face's line at ``y_m``."""
        return self.x0_m + self.slope * (y_m - self.y_mid_m)


@dataclass(frozen=True)
class Boundary:
    """A boundary of the paper's rules: at ``y_m``; ``kind`` is "boundary" (2 to 5 mm gap,
    or touching) or "edge" (one side of an empty space over 5 mm)."""

    y_m: float
    x_m: float
    kind: str


def split_surfaces(
    points: FloatArray, *, step_m: float = SAME_SURFACE_M, depth_step_m: float = DEPTH_STEP_M
) -> list[tuple[int, int]]:
    """Slices of y-sorted (descending) points (N, 3) that lie on one surface each.

    The points are cut where neighbours are ``step_m`` apart in y or ``depth_step_m`` in
    depth; a run of at least CORNER_POINTS points whose depth spans GROOVE_DEPTH_M or more
    is also cut at each groove (of at least GROOVE_POINTS points: a point whose depth lies
    GROOVE_DEPTH_M behind the mean of the points GROOVE_SPAN_M either side, at its run's
    deepest point, which belongs to neither side) and then where it turns a corner (the
    depth slope over CORNER_SPAN_M either side turns by CORNER_TURN, one side flatter than
    CORNER_FLAT_SLOPE: a spine face running on into its book's side face), the corner's
    pieces split again. Steps, grooves and turns must also stand NOISE_SIGMAS out of the
    points' depth noise (the robust sigma of the second differences over NOISE_POINTS
    neighbours: a plane's points lie on a line, so what is left is noise; a faint stripe's
    points scatter by a millimetre or more). One compiled pass
    (:func:`bookbot_bt.perception.kernels.surfaces.surfaces_kernel`)."""
    from bookbot_bt.perception.kernels.surfaces import surfaces_kernel

    bounds = surfaces_kernel(
        np.ascontiguousarray(points[:, 0], np.float64),
        np.ascontiguousarray(points[:, 1], np.float64),
        float(step_m),
        float(depth_step_m),
        SURFACE_LIMITS,
    )
    return [(int(a), int(b)) for a, b in bounds]


def _mean(values: FloatArray) -> float:
    """``values.mean()`` (numpy's pairwise sum over the count) without its dispatch."""
    return float(np.add.reduce(values) / len(values))


def _line(u: FloatArray, x: FloatArray) -> tuple[float, float]:
    """Least-squares slope and intercept of x over u."""
    um, xm = _mean(u), _mean(x)
    du = u - um
    suu = float(du @ du)
    slope = float(du @ (x - xm)) / suu if suu > 0 else 0.0
    return slope, xm - slope * um


def _std(values: FloatArray) -> float:
    """``np.std(values)``: the same sums, differences and square root, in one pass of calls."""
    d = values - np.add.reduce(values) / len(values)
    return math.sqrt(float(np.add.reduce(d * d)) / len(values))


def fit_face(points: FloatArray, start: int, stop: int) -> Face:
    """The depth line of a surface, fitted to its inner part (away from rounded edges)."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    y_first, y_last = float(y[0]), float(y[-1])
    width = y_first - y_last
    trim = min(0.004, 0.25 * width)
    inner = (y <= y_first - trim) & (y >= y_last + trim)
    if np.count_nonzero(inner) < 3:
        yi, xi = y.copy(), x.copy()
    else:
        yi, xi = y[inner], x[inner]
    y_mid = 0.5 * (y_first + y_last)
    if len(yi) >= 2 and float(yi.max()) - float(yi.min()) > 1e-6:
        u = yi - y_mid
        slope, x0 = _line(u, xi)
        # one pass of outlier rejection (titles do not move the stripe; noise might)
        resid = xi - (x0 + slope * u)
        keep = np.abs(resid) < max(3 * _std(resid), 2e-4)
        if np.count_nonzero(keep) >= 3:
            slope, x0 = _line(u[keep], xi[keep])
    else:
        slope, x0 = 0.0, float(np.median(xi))
    return Face(start, stop, float(x0), float(slope), float(y_mid))


def spine_faces(
    points: FloatArray,
    surfaces: list[tuple[int, int]],
    *,
    min_width_m: float = 0.005,
    max_slope: float = 0.6,
    max_behind_m: float = 0.04,
    merge: bool = True,
    narrow_m: float | None = None,
) -> list[Face]:
    """The surfaces that are spine faces, left to right; ``merge`` joins the two pieces of
    a spine whose stripe a dark title broke (the paper's rules alone do not).

    ``narrow_m`` (m) also admits faces down to that width that stand apart from their
    neighbours (:func:`stands_apart`): a thin book's rounded edges turn the stripe away
    and leave as little as 3 mm of it on a 6 mm book, set off by a gap, a groove or a depth
    step; a piece of a wider spine, cut off where its stripe bends or drops a point, runs
    on into the rest and stays out."""
    least = min_width_m if narrow_m is None else min(narrow_m, min_width_m)
    faces = []
    for start, stop in surfaces:
        if stop - start < 4:
            continue
        width = points[start, 1] - points[stop - 1, 1]
        if width < least:
            continue
        face = fit_face(points, start, stop)
        if abs(face.slope) > max_slope:
            continue
        faces.append(face)
    if not faces:
        return []

    def wide(face: Face) -> bool:
        return bool(points[face.start, 1] - points[face.stop - 1, 1] >= min_width_m)

    # the front is the wide faces' (a few stray points in front make no spine row)
    front = min(face.x0_m for face in ([f for f in faces if wide(f)] or faces))
    kept = [
        face
        for face in faces
        if face.x0_m <= front + max_behind_m and (wide(face) or face.x0_m >= front - NARROW_FRONT_M)
    ]
    kept = [face for i, face in enumerate(kept) if wide(face) or stands_apart(points, kept, i)]
    return merge_breaks(points, kept) if merge else kept


def touching(points: FloatArray, left: Face, right: Face) -> bool:
    """Whether two neighbouring faces' facing ends run on into each other: less than
    TOUCH_GAP_M apart in y, their end points within TOUCH_DEPTH_M in depth, and no groove
    between them (no point GROOVE_DEPTH_M behind both faces' depth lines)."""
    a, b = points[left.stop - 1], points[right.start]
    if a[1] - b[1] >= TOUCH_GAP_M or abs(a[0] - b[0]) >= TOUCH_DEPTH_M:
        return False
    return not any(
        x > max(left.depth_at(y), right.depth_at(y)) + GROOVE_DEPTH_M
        for x, y in points[left.stop : right.start, :2]
    )


def stands_apart(points: FloatArray, faces: list[Face], i: int) -> bool:
    """Whether face ``i`` touches neither neighbour (:func:`touching`)."""
    left = i > 0 and touching(points, faces[i - 1], faces[i])
    right = i + 1 < len(faces) and touching(points, faces[i], faces[i + 1])
    return not (left or right)


def merge_breaks(points: FloatArray, faces: list[Face]) -> list[Face]:
    """Join neighbouring faces that are one spine with its stripe broken (a dark title):
    one depth line runs through both, nothing else is seen between them, and neither
    facing end bends away as a rounded edge does."""
    out: list[Face] = []
    for face in faces:
        if out and _one_spine(points, out[-1], face):
            out[-1] = fit_face(points, out[-1].start, face.stop)
        else:
            out.append(face)
    return out


def _one_spine(points: FloatArray, left: Face, right: Face) -> bool:
    x_a, y_a = points[left.stop - 1, 0], points[left.stop - 1, 1]
    x_b, y_b = points[right.start, 0], points[right.start, 1]
    if y_a - y_b > MERGE_GAP_M or abs(left.slope - right.slope) > 0.1:
        return False
    between = points[left.stop : right.start]
    if len(between) and np.any(np.abs(between[:, 0] - left.depth_at(y_a)) > 0.001):
        return False  # something else is seen in the gap: it is a real one
    bend_a = x_a - left.depth_at(y_a)
    bend_b = x_b - right.depth_at(y_b)
    across = max(abs(left.depth_at(y_b) - x_b), abs(right.depth_at(y_a) - x_a))
    return bool(max(bend_a, bend_b) < MERGE_BEND_M and across < MERGE_DEPTH_M)


def paper_boundaries(points: FloatArray) -> list[Boundary]:
    """The paper's boundaries of y-sorted points: one per 2-5 mm gap (or groove), and
    one edge on each side of a gap over 5 mm (or of a depth step)."""
    faces = spine_faces(points, split_surfaces(points), merge=False)
    out: list[Boundary] = []
    for left, right in itertools.pairwise(faces):
        y_a, y_b = points[left.stop - 1, 1], points[right.start, 1]
        x_a, x_b = points[left.stop - 1, 0], points[right.start, 0]
        gap = y_a - y_b
        close = abs(x_a - x_b) < 0.01
        if gap <= BOUNDARY_GAP_M and close:
            out.append(Boundary(0.5 * (y_a + y_b), 0.5 * (x_a + x_b), "boundary"))
        else:
            out.append(Boundary(float(y_a), float(x_a), "edge"))
            out.append(Boundary(float(y_b), float(x_b), "edge"))
    return out
