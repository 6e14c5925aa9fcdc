"""The pipeline's faster forms give the same values, bit for bit, as the direct forms
they replace (kept here as references): the edge-line fit, the stripe's track.

Inputs are rendered shelves of every variation factor (seeds no benchmark uses) and
anchors both inside the image and at or past its border, where the fast forms fall back
to clamping.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.edge_lines import COARSE_ANGLES, COARSE_OFFSETS, FINE_ROWS
from bookbot_bt.perception.evaluate import varied_frames
from bookbot_bt.perception.inclination import fit_edge_slopes
from bookbot_bt.perception.render import FACTORS
from bookbot_bt.perception.stripe import TRACK_COLS, TRACK_ROWS, TRACK_SHARE, _strongest_track

FloatArray = NDArray[np.float64]
SEEDS = [[77, 3, 0], [77, 3, 1], [77, 3, 2]]


@pytest.fixture(scope="module")
def frames(sensor: SensorModel) -> list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]:
    out = []
    for i, seed in enumerate(SEEDS):
        laser, plain, _, _ = varied_frames(seed, tuple(FACTORS) if i else (), sensor)
        out.append((laser, plain))
    return out


# ------------------------------------------------------------------ reference forms
def _ref_gather(grad: NDArray[np.float32], rows: Any, cols: Any) -> Any:
    h, w = grad.shape
    r = np.rint(rows).astype(np.intp)
    c = np.rint(cols).astype(np.intp)
    inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
    flat = np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)
    return np.where(inside, grad.ravel()[flat], np.float32(0.0))


def _ref_gather_int(grad: NDArray[np.float32], r: Any, c: Any) -> Any:
    h, w = grad.shape
    return grad.ravel()[np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)]


def reference_fit(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> tuple[FloatArray, FloatArray, Any, FloatArray]:
    """The edge-line fit in its direct form (the code before the fast form)."""
    n = len(cols)
    coarse_rows = FINE_ROWS[::3]
    tan = np.tan(COARSE_ANGLES)
    table = np.rint(
        COARSE_OFFSETS[None, :, None] + tan[:, None, None] * coarse_rows[None, None, :]
    ).astype(np.int32)
    c = np.rint(cols).astype(np.int32)[:, None, None, None] + table[None]
    r = np.rint(rows).astype(np.int32)[:, None, None, None] + coarse_rows.astype(np.int32)
    g = _ref_gather_int(grad, r, c) * signs[:, None, None, None].astype(np.float32)
    score = np.maximum(g, 0.0).sum(axis=3).reshape(n, -1)
    best = np.argmax(score, axis=1)
    slope = tan[best // len(COARSE_OFFSETS)]
    col0 = cols + COARSE_OFFSETS[best % len(COARSE_OFFSETS)]
    fine_rows = FINE_ROWS
    inliers: Any = np.zeros(n, np.int64)
    rms = np.full(n, np.inf)
    for half_window in (3, 2):
        window = np.arange(-half_window, half_window + 1, dtype=np.float64)
        centre = col0[:, None] + slope[:, None] * fine_rows[None, :]
        cc = np.rint(centre)[:, :, None] + window[None, None, :]
        rr = np.broadcast_to((rows[:, None] + fine_rows[None, :])[:, :, None], cc.shape)
        g = _ref_gather(grad, rr, cc) * signs[:, None, None]
        k = np.clip(np.argmax(g, axis=2), 1, len(window) - 2)
        e, j = np.meshgrid(np.arange(n), np.arange(len(fine_rows)), indexing="ij")
        left, mid, right = g[e, j, k - 1], g[e, j, k], g[e, j, k + 1]
        denom = left - 2 * mid + right
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = np.where(denom < -1e-9, 0.5 * (left - right) / denom, 0.0)
        edge_col = cc[e, j, k] + np.clip(shift, -0.5, 0.5)
        peak = mid
        strong = peak > 0.3 * np.maximum(np.median(np.maximum(peak, 0), axis=1, keepdims=True), 1)
        use = strong & (peak > 8.0)
        for _ in range(2):
            w = use.astype(np.float64)
            sw = np.maximum(w.sum(axis=1), 1e-9)
            rm = (w * fine_rows).sum(axis=1) / sw
            cm = (w * edge_col).sum(axis=1) / sw
            dr = fine_rows[None, :] - rm[:, None]
            sxx = (w * dr * dr).sum(axis=1)
            sxy = (w * dr * (edge_col - cm[:, None])).sum(axis=1)
            ok = (w.sum(axis=1) >= 6) & (sxx > 1e-9)
            new_slope = np.where(ok, sxy / np.maximum(sxx, 1e-9), slope)
            new_col0 = np.where(ok, cm - new_slope * rm, col0)
            resid = edge_col - (new_col0[:, None] + new_slope[:, None] * fine_rows[None, :])
            use = use & (np.abs(resid) < 1.0)
        slope, col0 = new_slope, new_col0
        inliers = use.sum(axis=1)
        rms = np.sqrt(np.where(use, resid**2, 0.0).sum(axis=1) / np.maximum(inliers, 1))
    return slope, col0, inliers, rms


def reference_track(signal: NDArray[Any]) -> NDArray[np.intp]:
    """The stripe's track on the frame as it is (not transposed)."""
    height, width = signal.shape
    cols = np.arange(width)
    summed = cv2.boxFilter(signal, cv2.CV_32F, (1, 5), normalize=False)
    own = np.argmax(summed, axis=0)
    wide = cv2.boxFilter(signal, cv2.CV_16U, (TRACK_COLS, 5), normalize=False)
    centre = np.argmax(wide, axis=0)
    reach = np.arange(-TRACK_ROWS, TRACK_ROWS + 1)
    near = np.clip(centre[None, :] + reach[:, None], 0, height - 1)
    local = near[np.argmax(summed[near, cols[None, :]], axis=0), cols]
    keep = summed[local, cols] >= TRACK_SHARE * summed[own, cols]
    out: NDArray[np.intp] = np.where(keep, local, own)
    return out


# ------------------------------------------------------------------ the comparisons
def _anchors(rng: np.random.Generator, width: int, height: int) -> tuple[FloatArray, FloatArray]:
    """Anchors anywhere on the image, at its border and past it."""
    cols = np.concatenate(
        [rng.uniform(60, width - 60, 20), [0.3, 5.0, 30.0, width - 20.2, width - 1.0, -6.0]]
    )
    rows = np.concatenate(
        [rng.uniform(60, height - 60, 20), [200.0, 10.4, 230.0, 436.0, 100.0, 220.0]]
    )
    return cols, rows


def test_the_edge_line_fit_equals_its_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(5)
    for laser, plain in frames:
        for image in (plain, laser):
            rect = sensor.undistort(image)
            grad = np.asarray(cv2.Sobel(rect, cv2.CV_32F, 1, 0, ksize=3), np.float32)
            cols, rows = _anchors(rng, sensor.width, sensor.height)
            signs = np.where(rng.random(len(cols)) < 0.5, 1.0, -1.0)
            fast = fit_edge_slopes(grad, cols, rows, signs)
            ref = reference_fit(grad, cols, rows, signs)
            for got, want in zip(
                (fast.slope, fast.col0, fast.inliers, fast.rms_px), ref, strict=True
            ):
                assert np.array_equal(got, want, equal_nan=True)
            # all anchors inside (the unclamped path alone) and a single edge
            inner = slice(0, 20)
            fast = fit_edge_slopes(grad, cols[inner], rows[inner], signs[inner])
            assert np.array_equal(
                fast.slope, reference_fit(grad, cols[inner], rows[inner], signs[inner])[0]
            )
            one = fit_edge_slopes(grad, cols[-1:], rows[-1:], signs[-1:])
            assert np.array_equal(
                one.col0, reference_fit(grad, cols[-1:], rows[-1:], signs[-1:])[1]
            )


def test_the_stripe_track_equals_its_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    for laser, plain in frames:
        for signal in (cv2.subtract(laser, plain), laser):
            signal_t = cv2.transpose(signal)
            summed_t = cv2.boxFilter(signal_t, cv2.CV_32F, (5, 1), normalize=False)
            cols = np.arange(signal.shape[1])
            assert np.array_equal(
                _strongest_track(signal_t, summed_t, cols), reference_track(signal)
            )
