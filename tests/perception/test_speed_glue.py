"""The pipeline's glue in its leaner forms (fewer numpy calls per face and per pass) gives
the same values, bit for bit, as the forms it replaced (kept here as the references).

Inputs are the stripe's points of rendered shelves of every variation factor (seeds no
benchmark uses) and synthetic faces with outliers, too few points and flat runs.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import (
    DEPTH_STEP_M,
    Face,
    fit_face,
    spine_faces,
    split_surfaces,
)
from bookbot_bt.perception.ends import MIN_BEYOND, ends_seen
from bookbot_bt.perception.fuse import Ends
from bookbot_bt.perception.locate import analyse
from bookbot_bt.perception.spikes import (
    FLANK_GAP_COLS,
    FLANKS_AGREE_M,
    FRONT_M,
    MAX_COL_GAP,
    MAX_WIDTH_M,
    RUN_DEPTH_M,
    in_front_spikes,
)
from tests.perception.speed_refs import FramePairs

FloatArray = NDArray[np.float64]


@pytest.fixture(scope="module")
def stripe_points(sensor: SensorModel, varied_frame_pairs: FramePairs) -> list[FloatArray]:
    """The sorted stripe points of the rendered shelves."""
    return [np.array(analyse(laser, sensor, plain).points) for laser, plain in varied_frame_pairs]


# ------------------------------------------------------------------ the face's line
def _ref_line(u: FloatArray, x: FloatArray) -> tuple[float, float]:
    um, xm = float(u.mean()), float(x.mean())
    du = u - um
    suu = float(du @ du)
    slope = float(du @ (x - xm)) / suu if suu > 0 else 0.0
    return slope, xm - slope * um


def _ref_fit_face(points: FloatArray, start: int, stop: int) -> Face:
    y, x = points[start:stop, 1], points[start:stop, 0]
    width = y[0] - y[-1]
    trim = min(0.004, 0.25 * width)
    inner = (y <= y[0] - trim) & (y >= y[-1] + trim)
    if inner.sum() < 3:
        inner = np.ones(len(y), bool)
    yi, xi = y[inner], x[inner]
    y_mid = 0.5 * (y[0] + y[-1])
    if len(yi) >= 2 and np.ptp(yi) > 1e-6:
        slope, x0 = _ref_line(yi - y_mid, xi)
        resid = xi - (x0 + slope * (yi - y_mid))
        keep = np.abs(resid) < max(3 * float(np.std(resid)), 2e-4)
        if keep.sum() >= 3:
            slope, x0 = _ref_line(yi[keep] - y_mid, xi[keep])
    else:
        slope, x0 = 0.0, float(np.median(xi))
    return Face(start, stop, float(x0), float(slope), float(y_mid))


def _synthetic_points(rng: np.random.Generator, n: int, outliers: int) -> FloatArray:
    y = np.sort(rng.uniform(-0.05, 0.05, n))[::-1]
    x = 0.25 + rng.uniform(-0.2, 0.2) * y + rng.normal(0, 5e-5, n)
    x[rng.choice(n, size=min(outliers, n), replace=False)] += rng.normal(0, 2e-3, outliers)
    return np.column_stack([x, y, np.zeros(n)])


def test_fit_face_is_its_reference(stripe_points: list[FloatArray]) -> None:
    rng = np.random.default_rng(31)
    cases = []
    for points in stripe_points:
        cases += [(points, a, b) for a, b in split_surfaces(points) if b - a >= 1]
        cases += [(points, a, min(a + 150, len(points))) for a in range(0, len(points), 37)]
    for n, outliers in ((3, 0), (5, 1), (9, 2), (40, 4), (130, 9), (300, 20), (700, 31)):
        points = _synthetic_points(rng, n, outliers)
        cases.append((points, 0, n))
    flat = np.column_stack([np.full(6, 0.3), np.full(6, 0.01), np.zeros(6)])
    cases.append((flat, 0, 6))  # one y: the median's branch
    assert len(cases) > 80
    for points, a, b in cases:
        assert fit_face(points, a, b) == _ref_fit_face(points, a, b), (a, b)


# ------------------------------------------------------------------ the ends seen
def _ref_ends_seen(
    points: FloatArray, cols: FloatArray, faces: list[Face], ends: Ends
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    seen_l = np.array([k != "gap" for k in ends.kind_left], bool)
    seen_r = np.array([k != "gap" for k in ends.kind_right], bool)
    for i, face in enumerate(faces):
        for side, past in ((0, cols < cols[face.start]), (1, cols > cols[face.stop - 1])):
            if not past.any():
                continue
            off = np.abs(
                points[past, 0] - (face.x0_m + face.slope * (points[past, 1] - face.y_mid_m))
            )
            if int((off >= DEPTH_STEP_M).sum()) >= MIN_BEYOND:
                (seen_l if side == 0 else seen_r)[i] = True
    return seen_l, seen_r


def test_ends_seen_is_its_reference(stripe_points: list[FloatArray]) -> None:
    rng = np.random.default_rng(32)
    checked = 0
    for points in stripe_points:
        faces = spine_faces(points, split_surfaces(points))
        cols = np.sort(rng.uniform(0, 511, len(points)))
        n = len(faces)
        kinds = [("gap", "seam", "groove")[k] for k in rng.integers(0, 3, 2 * n)]
        nan = np.full(n, np.nan)
        ends = Ends(nan, nan, tuple(kinds[:n]), tuple(kinds[n:]), np.ones(n), np.ones(n))
        for subset in (faces, faces[::2], faces[1:2], []):
            m = len(subset)
            part = Ends(nan[:m], nan[:m], ends.kind_left[:m], ends.kind_right[:m], nan[:m], nan[:m])
            got = ends_seen(points, cols, subset, part)
            want = _ref_ends_seen(points, cols, subset, part)
            assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
            checked += m
    assert checked > 10


# ------------------------------------------------------------------ a ghost's spikes
def _ref_in_front_spikes(cols: FloatArray, points: FloatArray) -> NDArray[np.bool_]:
    n = len(cols)
    out = np.zeros(n, bool)
    if n < 3:
        return out
    x, y = points[:, 0], points[:, 1]
    breaks = (np.abs(np.diff(x)) >= RUN_DEPTH_M) | (np.diff(cols) > MAX_COL_GAP + 1)
    starts = np.concatenate([[0], np.nonzero(breaks)[0] + 1])
    stops = np.concatenate([starts[1:], [n]])
    for k in range(1, len(starts) - 1):
        a, b = int(starts[k]), int(stops[k])
        if cols[a] - cols[a - 1] > FLANK_GAP_COLS or cols[b] - cols[b - 1] > FLANK_GAP_COLS:
            continue
        if abs(y[a] - y[b - 1]) >= MAX_WIDTH_M:
            continue
        left, right = x[a - 1], x[b]
        if abs(left - right) > FLANKS_AGREE_M:
            continue
        if float(x[a:b].max()) <= min(left, right) - FRONT_M:
            out[a:b] = True
    return out


def test_in_front_spikes_is_its_reference(
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(33)
    cases = []
    for laser, plain in varied_frame_pairs:
        r = analyse(laser, sensor, plain)
        order = np.argsort(r.pixels[:, 0], kind="stable")
        cases.append((r.pixels[order, 0], np.array(r.points)[order]))
    for n in (0, 1, 2, 3, 5, 40, 400):
        cols = np.sort(rng.choice(np.arange(600), size=n, replace=False)).astype(np.float64)
        x = 0.25 + np.repeat(rng.uniform(-0.01, 0.01, 1 + n // 6), 6)[:n]
        spikes = rng.random(n) < 0.1
        x[spikes] -= rng.uniform(0.004, 0.02, int(spikes.sum()))  # ghosts in front
        y = -cols * 4e-4 + rng.normal(0, 2e-4, n)
        cases.append((cols, np.column_stack([x, y, np.zeros(n)])))
    marked = 0
    for cols, points in cases:
        got = in_front_spikes(cols, points)
        assert np.array_equal(got, _ref_in_front_spikes(cols, points))
        marked += int(got.sum())
    assert marked > 0
