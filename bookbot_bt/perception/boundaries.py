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

from bookbot_bt.perception.order_stats import clamp, median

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
#: Steps, grooves and corners must also stand NOISE_SIGMAS out of the points' depth noise,
#: measured over NOISE_POINTS neighbours.
NOISE_SIGMAS = 4.0
NOISE_POINTS = 15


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
    """Slices of y-sorted (descending) points (N, 3) that lie on one surface each."""
    n = len(points)
    if n == 0:
        return []
    noise = depth_noise(points[:, 0])
    dy = -np.diff(points[:, 1])
    dx = np.abs(np.diff(points[:, 0]))
    # a step must stand out of the points' own depth noise too (a faint stripe's points
    # scatter by a millimetre or more)
    step = np.maximum(depth_step_m, NOISE_SIGMAS * math.sqrt(2) * np.maximum(noise[1:], noise[:-1]))
    cut = np.nonzero((dy >= step_m) | (dx >= step))[0] + 1
    bounds = np.concatenate([[0], cut, [n]])
    runs = [(int(a), int(b)) for a, b in itertools.pairwise(bounds)]
    out: list[tuple[int, int]] = []
    for start, stop in runs:
        if stop - start < 8 or np.ptp(points[start:stop, 0]) < GROOVE_DEPTH_M:
            out.append((start, stop))  # too short, or too flat for a groove or a corner
            continue
        for a, b in split_grooves(points, start, stop, noise):
            out.extend(split_corners(points, a, b, noise))
    return out


def depth_noise(x: FloatArray) -> FloatArray:
    """Per point, the depth noise (m) of the y-sorted points around it: the robust sigma
    of the second differences over NOISE_POINTS neighbours (a plane's points lie on a
    line, so what is left is noise; a step or a groove touches a few of them only)."""
    n = len(x)
    if n < 3:
        return np.zeros(n)
    d2 = np.abs(x[1:-1] - 0.5 * (x[:-2] + x[2:]))
    d2 = np.concatenate([d2[:1], d2, d2[-1:]])
    half = NOISE_POINTS // 2
    padded = np.pad(d2, half, mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1)
    out: FloatArray = 1.4826 * median(windows, axis=1) / math.sqrt(1.5)
    return out


def split_corners(
    points: FloatArray, start: int, stop: int, noise: FloatArray | None = None
) -> list[tuple[int, int]]:
    """Split a continuous surface where it turns a corner: a spine face that runs on into
    the side face of its book (seen when the book leans or stands off the axis)."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    n = stop - start
    if n < 8:
        return [(start, stop)]
    span = 0.002
    ridx = clamp(np.searchsorted(-y, -y + span), 0, n - 1)
    lidx = clamp(np.searchsorted(-y, -y - span, side="right") - 1, 0, n - 1)
    i = np.arange(n)
    valid = (ridx > i) & (lidx < i)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_left = (x - x[lidx]) / (y[lidx] - y)
        s_right = (x[ridx] - x) / (y - y[ridx])
    turn = np.where(valid, np.abs(s_right - s_left), 0.0)
    flat = np.minimum(np.abs(s_left), np.abs(s_right)) < CORNER_FLAT_SLOPE
    # the turn of slopes over `span` either side: sqrt(6) sigma / span of depth noise
    sigma = np.zeros(n) if noise is None else noise[start:stop]
    corner = valid & flat & (turn > np.maximum(CORNER_TURN, NOISE_SIGMAS * 2.45 * sigma / span))
    if not corner.any():
        return [(start, stop)]
    cut = int(np.argmax(np.where(corner, turn, -1.0)))
    if cut < 2 or cut > n - 3:
        return [(start, stop)]
    return split_corners(points, start, start + cut, noise) + split_corners(
        points, start + cut, stop, noise
    )


def split_grooves(
    points: FloatArray, start: int, stop: int, noise: FloatArray | None = None
) -> list[tuple[int, int]]:
    """Split a continuous surface where a groove (touching rounded edges) dents its depth."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    n = stop - start
    if n < 12:
        return [(start, stop)]
    span = 0.0045
    ridx = np.searchsorted(-y, -y + span)  # first point at least span to the right
    lidx = np.searchsorted(-y, -y - span, side="right") - 1  # last point span to the left
    valid = (ridx < n) & (lidx >= 0)
    ridx = clamp(ridx, 0, n - 1)
    lidx = clamp(lidx, 0, n - 1)
    bump = x - 0.5 * (x[ridx] + x[lidx])
    sigma = np.zeros(n) if noise is None else noise[start:stop]
    # a point's bump over the mean of two others: sqrt(1.5) sigma of depth noise
    groove = valid & (bump > np.maximum(GROOVE_DEPTH_M, NOISE_SIGMAS * 1.22 * sigma))
    if not groove.any():
        return [(start, stop)]
    # each run of groove points is cut at its deepest point
    change = np.diff(np.concatenate([[0], groove.astype(np.int8), [0]]))
    run_starts, run_stops = np.nonzero(change == 1)[0], np.nonzero(change == -1)[0]
    cuts = [int(a) + int(np.argmax(bump[a:b])) for a, b in zip(run_starts, run_stops, strict=True)]
    out: list[tuple[int, int]] = []
    prev = start
    for c in cuts:
        # the deepest point belongs to neither face
        if start + c > prev:
            out.append((prev, start + c))
        prev = start + c + 1
    if stop > prev:
        out.append((prev, stop))
    return out


def _line(u: FloatArray, x: FloatArray) -> tuple[float, float]:
    """Least-squares slope and intercept of x over u."""
    um, xm = float(u.mean()), float(x.mean())
    du = u - um
    suu = float(du @ du)
    slope = float(du @ (x - xm)) / suu if suu > 0 else 0.0
    return slope, xm - slope * um


def fit_face(points: FloatArray, start: int, stop: int) -> Face:
    """The depth line of a surface, fitted to its inner part (away from rounded edges)."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    width = y[0] - y[-1]
    trim = min(0.004, 0.25 * width)
    inner = (y <= y[0] - trim) & (y >= y[-1] + trim)
    if inner.sum() < 3:
        inner = np.ones(len(y), bool)
    yi, xi = y[inner], x[inner]
    y_mid = 0.5 * (y[0] + y[-1])
    if len(yi) >= 2 and np.ptp(yi) > 1e-6:
        slope, x0 = _line(yi - y_mid, xi)
        # one pass of outlier rejection (titles do not move the stripe; noise might)
        resid = xi - (x0 + slope * (yi - y_mid))
        keep = np.abs(resid) < max(3 * float(np.std(resid)), 2e-4)
        if keep.sum() >= 3:
            slope, x0 = _line(yi[keep] - y_mid, xi[keep])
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
) -> list[Face]:
    """The surfaces that are spine faces, left to right; ``merge`` joins the two pieces of
    a spine whose stripe a dark title broke (the paper's rules alone do not)."""
    faces = []
    for start, stop in surfaces:
        if stop - start < 4:
            continue
        width = points[start, 1] - points[stop - 1, 1]
        if width < min_width_m:
            continue
        face = fit_face(points, start, stop)
        if abs(face.slope) > max_slope:
            continue
        faces.append(face)
    if not faces:
        return []
    front = min(face.x0_m for face in faces)
    kept = [face for face in faces if face.x0_m <= front + max_behind_m]
    return merge_breaks(points, kept) if merge else kept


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
