"""The surfaces' cuts in their compiled form give the same slices as their numpy form
(kept here as the reference).

Inputs are the stripe's points of rendered shelves of every variation factor (seeds no
benchmark uses) and synthetic rows of faces with grooves, corners, steps and noise.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import (
    CORNER_FLAT_SLOPE,
    CORNER_TURN,
    DEPTH_STEP_M,
    GROOVE_DEPTH_M,
    NOISE_POINTS,
    NOISE_SIGMAS,
    SAME_SURFACE_M,
    split_surfaces,
)
from bookbot_bt.perception.locate import analyse
from tests.perception.speed_refs import FramePairs

FloatArray = NDArray[np.float64]


# ------------------------------------------------------------------ the surfaces
def _ref_split_surfaces(
    points: FloatArray, *, step_m: float = SAME_SURFACE_M, depth_step_m: float = DEPTH_STEP_M
) -> list[tuple[int, int]]:
    """Slices of y-sorted (descending) points (N, 3) that lie on one surface each."""
    n = len(points)
    if n == 0:
        return []
    noise = _ref_depth_noise(points[:, 0])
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
        for a, b in _ref_split_grooves(points, start, stop, noise):
            out.extend(_ref_split_corners(points, a, b, noise))
    return out


def _ref_depth_noise(x: FloatArray) -> FloatArray:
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
    out: FloatArray = 1.4826 * np.median(windows, axis=1) / math.sqrt(1.5)
    return out


def _ref_split_corners(
    points: FloatArray, start: int, stop: int, noise: FloatArray | None = None
) -> list[tuple[int, int]]:
    """Split a continuous surface where it turns a corner: a spine face that runs on into
    the side face of its book (seen when the book leans or stands off the axis)."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    n = stop - start
    if n < 8:
        return [(start, stop)]
    span = 0.002
    ridx = np.clip(np.searchsorted(-y, -y + span), 0, n - 1)
    lidx = np.clip(np.searchsorted(-y, -y - span, side="right") - 1, 0, n - 1)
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
    return _ref_split_corners(points, start, start + cut, noise) + _ref_split_corners(
        points, start + cut, stop, noise
    )


def _ref_split_grooves(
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
    ridx = np.clip(ridx, 0, n - 1)
    lidx = np.clip(lidx, 0, n - 1)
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


def _shelf_points(rng: np.random.Generator) -> FloatArray:
    """Points along y (descending) over faces with grooves, corners, steps and gaps."""
    ys, xs = [], []
    y = 0.12
    x0 = 0.3
    for _ in range(int(rng.integers(4, 9))):
        width = float(rng.uniform(0.006, 0.05))
        n = max(int(width / 0.0004), 3)
        yy = y - np.linspace(0.0, width, n)
        xx = x0 + rng.uniform(-0.2, 0.2) * (yy - yy.mean())
        kind = rng.integers(0, 4)
        if kind == 0:  # a groove in the middle
            xx += 0.003 * np.exp(-(((yy - yy.mean()) / 0.0015) ** 2))
        elif kind == 1:  # a corner into the book's side
            bend = yy < yy.mean()
            xx[bend] += 2.5 * (yy.mean() - yy[bend])
        xx += rng.normal(0.0, float(rng.choice([2e-5, 1e-4, 6e-4])), n)
        ys.append(yy)
        xs.append(xx)
        y = float(yy[-1]) - float(rng.choice([0.0004, 0.001, 0.003, 0.008]))
        x0 += float(rng.choice([0.0, 0.0, 0.002, 0.005, -0.004]))
    yv, xv = np.concatenate(ys), np.concatenate(xs)
    if rng.random() < 0.3:
        yv[5:9] = yv[5]  # points at one y
    if rng.random() < 0.5:
        # a noisy run's y steps back here and there (the searches then run on unsorted y)
        for k in rng.integers(1, len(yv) - 1, 6):
            yv[k], yv[k + 1] = yv[k + 1], yv[k]
    return np.column_stack([xv, yv, np.zeros(len(yv))])


def test_the_surfaces_equal_their_direct_form(
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(18)
    pieces = 0
    for laser, plain in varied_frame_pairs:
        for other in (plain, None):
            points = analyse(laser, sensor, other).points
            assert split_surfaces(points) == _ref_split_surfaces(points)
            pieces += len(split_surfaces(points))
    for _ in range(60):
        points = _shelf_points(rng)
        for kwargs in ({}, {"step_m": 0.004}, {"depth_step_m": 0.001}):
            assert split_surfaces(points, **kwargs) == _ref_split_surfaces(points, **kwargs)
        pieces += len(split_surfaces(points))
    assert split_surfaces(np.zeros((0, 3))) == []
    assert split_surfaces(np.zeros((2, 3))) == _ref_split_surfaces(np.zeros((2, 3)))
    assert pieces >= 200
