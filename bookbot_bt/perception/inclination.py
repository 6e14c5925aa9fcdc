"""Spine inclination from the vertical edges of the rectified image (paper 2.6).

Two methods, both on the undistorted image and both converted to a physical lean with
``lean = atan(k * fy / fx)`` (SENSOR.md), k being the edge's slope d col / d row:

- :func:`fit_edge_slopes` (the default): per spine edge, a coarse search of lines through
  the edge point (every 3 degrees from -45 to +45, a few px of offset) on the signed
  horizontal gradient (a left edge rises from dark to bright, a right edge falls), then
  a sub-pixel edge position in every row near the stripe and a least-squares line with
  outliers rejected. All edges of a frame are processed in one vectorised batch.
- :func:`paper_edge_slopes`: the paper's method, a 100 x 5 px rectangle centred on each
  boundary point, rotated from -45 to +45 degrees in 1 degree steps over the binarised
  edge image, taking the angle with the most edge pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.order_stats import clamp, median

FloatArray = NDArray[np.float64]

COARSE_ANGLES = np.radians(np.arange(-45.0, 45.1, 3.0))
COARSE_OFFSETS = np.array([-4.0, -2.0, 0.0, 2.0, 4.0])
HALF_ROWS = 40
SKIP_ROWS = 4
PAPER_ANGLES = np.radians(np.arange(-45.0, 45.1, 1.0))


@dataclass(frozen=True)
class EdgeFit:
    """Fitted edge lines ``col = col0 + slope * (row - row0)`` for a batch of edges.

    Attributes:
        slope: d col / d row of each edge (rectified image).
        col0: the line's column at the anchor row.
        inliers: rows that support each line.
        rms_px: the rms distance of those rows to the line.
    """

    slope: FloatArray
    col0: FloatArray
    inliers: NDArray[np.int64]
    rms_px: FloatArray

    @property
    def weight(self) -> FloatArray:
        """Confidence of each line: support over residual spread."""
        w: FloatArray = self.inliers / (self.rms_px**2 + 0.05**2)
        return w


def _gather(grad: NDArray[np.float32], rows: FloatArray, cols: FloatArray) -> FloatArray:
    """Nearest-pixel samples; samples off the image read 0."""
    h, w = grad.shape
    r = np.rint(rows).astype(np.intp)
    c = np.rint(cols).astype(np.intp)
    inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
    flat = clamp(r, 0, h - 1) * w + clamp(c, 0, w - 1)
    out: FloatArray = np.where(inside, grad.ravel()[flat], np.float32(0.0))
    return out


def _gather_int(
    grad: NDArray[np.float32], r: NDArray[np.integer[Any]], c: NDArray[np.integer[Any]]
) -> FloatArray:
    """Samples at integer pixels, clamped to the image."""
    h, w = grad.shape
    flat = clamp(r, 0, h - 1) * w + clamp(c, 0, w - 1)
    out: FloatArray = grad.ravel()[flat]
    return out


def _rows() -> FloatArray:
    r = np.arange(-HALF_ROWS, HALF_ROWS + 1, dtype=np.float64)
    return r[np.abs(r) > SKIP_ROWS]


#: Columns either side of an edge and rows above and below the stripe (the nearest
#: SIGN_SKIP_ROWS left out) over which an edge's contrast is read.
SIGN_HALF_COLS = 5
SIGN_HALF_ROWS = 30
SIGN_SKIP_ROWS = 6
#: A book darker than what lies beyond its edge by this many grey levels there has that
#: edge's gradient reversed (a dark spine beside a brighter one).
SIGN_MIN_CONTRAST = 4.0


def edge_signs(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, inside: FloatArray
) -> FloatArray:
    """The sign of each edge's horizontal gradient: +1 where the image brightens from
    left to right across it, -1 where it darkens. ``inside`` is +1 for a book's left edge
    (the book lies to its right) and -1 for a right edge; the sign is that of a book
    brighter than its surroundings (``inside``) unless the book is clearly darker there.

    The sum of a Sobel x response over 2 w + 1 columns telescopes to 8 times the mean
    intensity step across them, so the rows' sums over the window give the step."""
    cols = np.asarray(cols, np.float64)
    inside = np.asarray(inside, np.float64)
    if len(cols) == 0:
        empty: FloatArray = inside.copy()
        return empty
    r = np.arange(-SIGN_HALF_ROWS, SIGN_HALF_ROWS + 1)
    r = r[np.abs(r) > SIGN_SKIP_ROWS]
    c = np.arange(-SIGN_HALF_COLS, SIGN_HALF_COLS + 1)
    rr = np.rint(rows).astype(np.intp)[:, None, None] + r[None, :, None]
    cc = np.rint(cols).astype(np.intp)[:, None, None] + c[None, None, :]
    samples = _gather_int(grad, rr, np.broadcast_to(cc, (len(cols), len(r), len(c))))
    step = samples.sum(axis=2).mean(axis=1) / 8.0  # right side minus left side
    reversed_ = step * inside < -SIGN_MIN_CONTRAST
    out: FloatArray = np.where(reversed_, -inside, inside)
    return out


def _coarse_table() -> tuple[FloatArray, FloatArray, NDArray[np.int32]]:
    """The coarse search's rows, slopes and integer column offsets (angle, offset, row)
    from the rounded anchor; constant, built once."""
    coarse_rows = _rows()[::3]
    tan = np.tan(COARSE_ANGLES)
    table = np.rint(
        COARSE_OFFSETS[None, :, None] + tan[:, None, None] * coarse_rows[None, None, :]
    ).astype(np.int32)
    return coarse_rows, tan, table


_COARSE = _coarse_table()


def fit_edge_slopes(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> EdgeFit:
    """Lines of the edges anchored at (cols, rows) on a signed horizontal gradient image.

    Args:
        grad: d intensity / d col of the rectified image (a Sobel x pass).
        cols, rows: each edge's anchor (rectified px), where the stripe meets it.
        signs: +1 for edges that rise from left to right (a book's left edge), -1 else.
    """
    cols = np.asarray(cols, np.float64)
    rows = np.asarray(rows, np.float64)
    signs = np.asarray(signs, np.float64)
    n = len(cols)
    if n == 0:
        z = np.zeros(0)
        return EdgeFit(z, z.copy(), np.zeros(0, np.int64), z.copy())
    coarse_rows, tan, table = _COARSE
    # 32-bit pixel indices: the coarse search's arrays are its cost (edges x 3,720)
    base_c = np.rint(cols).astype(np.int32)
    base_r = np.rint(rows).astype(np.int32)
    c = base_c[:, None, None, None] + table[None]
    r = base_r[:, None, None, None] + coarse_rows.astype(np.int32)[None, None, None, :]
    g = _gather_int(grad, r, c) * signs[:, None, None, None].astype(np.float32)
    score = np.maximum(g, 0.0).sum(axis=3).reshape(n, -1)
    best = np.argmax(score, axis=1)
    slope = tan[best // len(COARSE_OFFSETS)]
    col0 = cols + COARSE_OFFSETS[best % len(COARSE_OFFSETS)]
    fine_rows = _rows()
    inliers = np.zeros(n, np.int64)
    rms = np.full(n, np.inf)
    for half_window in (3, 2):
        window = np.arange(-half_window, half_window + 1, dtype=np.float64)
        centre = col0[:, None] + slope[:, None] * fine_rows[None, :]  # (edge, row)
        cc = np.rint(centre)[:, :, None] + window[None, None, :]
        rr = np.broadcast_to((rows[:, None] + fine_rows[None, :])[:, :, None], cc.shape)
        g = _gather(grad, rr, cc) * signs[:, None, None]
        k = clamp(np.argmax(g, axis=2), 1, len(window) - 2)
        e, j = np.meshgrid(np.arange(n), np.arange(len(fine_rows)), indexing="ij")
        left, mid, right = g[e, j, k - 1], g[e, j, k], g[e, j, k + 1]
        denom = left - 2 * mid + right
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = np.where(denom < -1e-9, 0.5 * (left - right) / denom, 0.0)
        edge_col = cc[e, j, k] + clamp(shift, -0.5, 0.5)
        peak = mid
        strong = peak > 0.3 * np.maximum(median(np.maximum(peak, 0), axis=1, keepdims=True), 1)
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
        res2 = np.where(use, resid**2, 0.0).sum(axis=1) / np.maximum(inliers, 1)
        rms = np.sqrt(res2)
    return EdgeFit(slope, col0, inliers.astype(np.int64), rms)


def _paper_offsets() -> tuple[FloatArray, FloatArray]:
    along = np.arange(-50, 50, dtype=np.float64)
    across = np.arange(-2, 3, dtype=np.float64)
    grid_a, grid_b = np.meshgrid(along, across, indexing="ij")
    a, b = grid_a.ravel(), grid_b.ravel()
    sin, cos = np.sin(PAPER_ANGLES)[:, None], np.cos(PAPER_ANGLES)[:, None]
    # direction along the edge: (d col, d row) = (sin, cos); across: (cos, -sin)
    dcol = a[None, :] * sin + b[None, :] * cos
    drow = a[None, :] * cos - b[None, :] * sin
    return dcol, drow


def paper_edge_slopes(
    edges: NDArray[np.uint8], cols: FloatArray, rows: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The paper's slope d col / d row at each boundary point on a binary edge image, and
    the number of edge pixels in the best rectangle."""
    cols = np.asarray(cols, np.float64)
    rows = np.asarray(rows, np.float64)
    if len(cols) == 0:
        return np.zeros(0), np.zeros(0)
    dcol, drow = _paper_offsets()
    binary = (edges > 0).astype(np.float32)
    out = np.zeros(len(cols))
    support = np.zeros(len(cols))
    for i, (c, r) in enumerate(zip(cols, rows, strict=True)):
        counts = _gather(binary, r + drow, c + dcol).sum(axis=1)
        best = np.flatnonzero(counts == counts.max())
        out[i] = np.tan(PAPER_ANGLES[best].mean())
        support[i] = counts.max()
    return out, support
