"""The edge-line fit's inner loops, at a fraction of their call cost.

:func:`~bookbot_bt.perception.inclination.fit_edge_slopes` (the algorithm and its
constants are described there) samples the gradient image at a few thousand pixels per
edge: a coarse search of lines (angle x offset x row), then a window of columns around the
line in every row, twice. On a frame's 10 to 30 edges the arrays are small and the cost is
numpy's per-call overhead: clamping every index to the image, broadcasting row and column
grids, picking the best sample of each window through meshgrid indices. Here

- pixel indices are flat and 32-bit, and only the edges whose samples could leave the
  image are clamped (the others are read directly, the same pixels);
- each row's window sample at its argmax and the neighbours either side are read from the
  flattened window array, with no index grids;
- the fixed rows and the coarse table are built once.

Every value is the same as the direct form gives, bit for bit (the operations on each
sample are the same, in the same order): ``tests/perception/test_speed_equivalence.py``
holds it to a reference copy of the direct form.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.order_stats import clamp, median

FloatArray = NDArray[np.float64]

COARSE_ANGLES = np.radians(np.arange(-45.0, 45.1, 3.0))
COARSE_OFFSETS = np.array([-4.0, -2.0, 0.0, 2.0, 4.0])
HALF_ROWS = 40
SKIP_ROWS = 4


def _fine_rows() -> FloatArray:
    r = np.arange(-HALF_ROWS, HALF_ROWS + 1, dtype=np.float64)
    out: FloatArray = r[np.abs(r) > SKIP_ROWS]
    return out


FINE_ROWS = _fine_rows()
FINE_ROWS.setflags(write=False)
COARSE_ROWS = FINE_ROWS[::3].copy()
COARSE_ROWS.setflags(write=False)
_TAN = np.tan(COARSE_ANGLES)
#: Column offsets of the coarse search from the rounded anchor, (angle, offset, row).
_TABLE_COLS = np.rint(
    COARSE_OFFSETS[None, :, None] + _TAN[:, None, None] * COARSE_ROWS[None, None, :]
).astype(np.int32)
_TABLE_ROWS = COARSE_ROWS.astype(np.int32)
#: How far (px) the coarse search reads from its anchor, in columns and in rows.
_REACH_COLS = int(np.abs(_TABLE_COLS).max())
_REACH_ROWS = int(np.abs(_TABLE_ROWS).max())


def _gather_clamped(grad: NDArray[np.float32], r: Any, c: Any) -> NDArray[np.float32]:
    """Samples at integer pixels, clamped to the image."""
    h, w = grad.shape
    flat = clamp(r, 0, h - 1) * w + clamp(c, 0, w - 1)
    out: NDArray[np.float32] = grad.ravel()[flat]
    return out


def coarse_scores(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> NDArray[np.float32]:
    """Per edge and line of the coarse search, the sum of the positive signed gradient
    over the line's rows; (edges, angles x offsets). Samples off the image read the
    nearest pixel on it."""
    n = len(cols)
    h, w = grad.shape
    base_c = np.rint(cols).astype(np.int32)
    base_r = np.rint(rows).astype(np.int32)
    inner = (
        (base_c >= _REACH_COLS)
        & (base_c < w - _REACH_COLS)
        & (base_r >= _REACH_ROWS)
        & (base_r < h - _REACH_ROWS)
    )
    flat_grad = grad.ravel()
    if inner.all():  # every sample on the image: no clamping needed
        flat = (base_r * np.int32(w) + base_c)[:, None, None, None] + (
            _TABLE_ROWS[None, None, :] * np.int32(w) + _TABLE_COLS
        )[None]
    else:
        r = clamp(base_r[:, None, None, None] + _TABLE_ROWS[None, None, None, :], 0, h - 1)
        c = clamp(base_c[:, None, None, None] + _TABLE_COLS[None], 0, w - 1)
        flat = r * np.int32(w) + c
    g = np.take(flat_grad, flat)  # np.take: fancy indexing by int32 costs 4 x more
    g *= signs[:, None, None, None].astype(np.float32)
    out: NDArray[np.float32] = np.maximum(g, 0.0).sum(axis=3).reshape(n, -1)
    return out


def _window_samples(
    grad: NDArray[np.float32], rows: FloatArray, centre_cols: FloatArray, half_window: int
) -> NDArray[np.float32]:
    """Nearest-pixel samples at rows ``rows`` (edge, row; rounded here) and columns
    ``centre_cols + (-half_window .. half_window)`` (integer valued); (edge, row, window).
    Samples off the image read 0."""
    h, w = grad.shape
    r = np.rint(rows).astype(np.intp)[:, :, None]
    c = centre_cols.astype(np.intp)[:, :, None] + np.arange(-half_window, half_window + 1)
    flat_grad = grad.ravel()
    lo_c, hi_c = int(c[:, :, 0].min()), int(c[:, :, -1].max())
    if r.min() >= 0 and r.max() < h and lo_c >= 0 and hi_c < w:
        out: NDArray[np.float32] = np.take(flat_grad, r * w + c)
        return out
    inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
    flat = clamp(r, 0, h - 1) * w + clamp(c, 0, w - 1)
    out = np.where(inside, np.take(flat_grad, flat), np.float32(0.0))
    return out


def refine_lines(
    grad: NDArray[np.float32],
    rows: FloatArray,
    signs: FloatArray,
    slope: FloatArray,
    col0: FloatArray,
) -> tuple[FloatArray, FloatArray, NDArray[np.int64], FloatArray]:
    """Sub-pixel edge columns in every row near the anchor rows and least-squares lines
    through them (outliers rejected), two rounds with narrowing windows, from the coarse
    lines (``slope``, ``col0``); returns slope, col0, inliers and rms (px)."""
    n = len(rows)
    fine_rows = FINE_ROWS
    m = len(fine_rows)
    sample_rows = rows[:, None] + fine_rows[None, :]
    inliers = np.zeros(n, np.int64)
    rms = np.full(n, np.inf)
    for half_window in (3, 2):
        size = 2 * half_window + 1
        centre = np.rint(col0[:, None] + slope[:, None] * fine_rows[None, :])  # (edge, row)
        g = _window_samples(grad, sample_rows, centre, half_window) * signs[:, None, None]
        k = clamp(np.argmax(g, axis=2), 1, size - 2)
        flat = g.ravel()
        at = np.arange(n * m).reshape(n, m) * size + k
        left, mid, right = np.take(flat, at - 1), np.take(flat, at), np.take(flat, at + 1)
        denom = left - 2 * mid + right
        bowed = denom < -1e-9  # a peak: the parabola's vertex (elsewhere no shift)
        shift = np.divide(0.5 * (left - right), denom, out=np.zeros_like(denom), where=bowed)
        edge_col = (centre + (k - half_window).astype(np.float64)) + clamp(shift, -0.5, 0.5)
        peak = mid
        strong = peak > 0.3 * np.maximum(median(np.maximum(peak, 0), axis=1, keepdims=True), 1)
        use = strong & (peak > 8.0)
        for _ in range(2):
            w = use.astype(np.float64)
            count = w.sum(axis=1)
            sw = np.maximum(count, 1e-9)
            rm = (w @ fine_rows) / sw  # sums of integers: exact in any order
            cm = (w * edge_col).sum(axis=1) / sw
            dr = fine_rows[None, :] - rm[:, None]
            w_dr = w * dr
            sxx = (w_dr * dr).sum(axis=1)
            sxy = (w_dr * (edge_col - cm[:, None])).sum(axis=1)
            ok = (count >= 6) & (sxx > 1e-9)
            new_slope = np.where(ok, sxy / np.maximum(sxx, 1e-9), slope)
            new_col0 = np.where(ok, cm - new_slope * rm, col0)
            resid = edge_col - (new_col0[:, None] + new_slope[:, None] * fine_rows[None, :])
            use = use & (np.abs(resid) < 1.0)
        slope, col0 = new_slope, new_col0
        inliers = use.sum(axis=1)
        res2 = np.where(use, resid**2, 0.0).sum(axis=1) / np.maximum(inliers, 1)
        rms = np.sqrt(res2)
    return slope, col0, inliers.astype(np.int64), rms


def fit_lines(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> tuple[FloatArray, FloatArray, NDArray[np.int64], FloatArray]:
    """The edge lines anchored at (cols, rows) with gradient signs ``signs``: slope
    d col / d row, col0 at the anchor row, inliers, rms (px); see
    :func:`~bookbot_bt.perception.inclination.fit_edge_slopes`."""
    score = coarse_scores(grad, cols, rows, signs)
    best = np.argmax(score, axis=1)
    slope = _TAN[best // len(COARSE_OFFSETS)]
    col0 = cols + COARSE_OFFSETS[best % len(COARSE_OFFSETS)]
    return refine_lines(grad, rows, signs, slope, col0)
