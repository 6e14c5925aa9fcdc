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

from bookbot_bt.perception.edge_lines import COARSE_ANGLES as COARSE_ANGLES
from bookbot_bt.perception.edge_lines import COARSE_OFFSETS as COARSE_OFFSETS
from bookbot_bt.perception.edge_lines import HALF_ROWS as HALF_ROWS
from bookbot_bt.perception.edge_lines import SKIP_ROWS as SKIP_ROWS
from bookbot_bt.perception.edge_lines import fit_lines
from bookbot_bt.perception.order_stats import clamp

FloatArray = NDArray[np.float64]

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


#: Columns either side of an edge and rows above and below the stripe (the nearest
#: SIGN_SKIP_ROWS left out) over which an edge's contrast is read.
SIGN_HALF_COLS = 5
SIGN_HALF_ROWS = 30
SIGN_SKIP_ROWS = 6
#: A book darker than what lies beyond its edge by this many grey levels there has that
#: edge's gradient reversed (a dark spine beside a brighter one).
SIGN_MIN_CONTRAST = 4.0
#: The rows read, relative to the stripe's.
SIGN_ROWS = np.array(
    [r for r in range(-SIGN_HALF_ROWS, SIGN_HALF_ROWS + 1) if abs(r) > SIGN_SKIP_ROWS], np.int64
)


def edge_signs(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, inside: FloatArray
) -> FloatArray:
    """The sign of each edge's horizontal gradient: +1 where the image brightens from
    left to right across it, -1 where it darkens. ``inside`` is +1 for a book's left edge
    (the book lies to its right) and -1 for a right edge; the sign is that of a book
    brighter than its surroundings (``inside``) unless the book is clearly darker there.

    The sum of a Sobel x response over 2 w + 1 columns telescopes to 8 times the mean
    intensity step across them, so the rows' sums over the window give the step. One
    compiled pass (:func:`bookbot_bt.perception.kernels.signs.signs_kernel`)."""
    cols = np.asarray(cols, np.float64)
    inside = np.asarray(inside, np.float64)
    if len(cols) == 0:
        empty: FloatArray = inside.copy()
        return empty
    from bookbot_bt.perception.kernels.signs import signs_kernel

    out: FloatArray = signs_kernel(
        np.ascontiguousarray(grad, np.float32),
        np.ascontiguousarray(cols),
        np.ascontiguousarray(rows, np.float64),
        np.ascontiguousarray(inside),
        SIGN_ROWS,
        SIGN_HALF_COLS,
        SIGN_MIN_CONTRAST,
    )
    return out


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
    if len(cols) == 0:
        z = np.zeros(0)
        return EdgeFit(z, z.copy(), np.zeros(0, np.int64), z.copy())
    # the batch's inner loops live in edge_lines (the same values, at less call cost)
    return EdgeFit(*fit_lines(grad, cols, rows, signs))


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
