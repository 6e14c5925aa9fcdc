"""The edge-line fit's inner loops, compiled.

:func:`~bookbot_bt.perception.inclination.fit_edge_slopes` (the algorithm and its
constants are described there) samples the gradient image at a few thousand pixels per
edge: a coarse search of lines (angle x offset x row), then a window of columns around the
line in every row, twice. On a frame's 10 to 30 edges the arrays are small, and in numpy
the cost was its per-call overhead (about 60 calls a batch, 1.2 ms a frame pair). The
kernel (:mod:`bookbot_bt.perception.kernels.lines`) runs the same arithmetic per edge in
one compiled pass.

Every value is the same as the direct form gives, bit for bit (the operations on each
sample are the same, in the same order, the sums in numpy's pairwise order):
``tests/perception/test_speed_equivalence.py`` holds it to a reference copy of the direct
form.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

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
# the kernel's sums take at most 128 values (numpy's pairwise block, unsplit)
assert len(FINE_ROWS) <= 128


def fit_lines(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> tuple[FloatArray, FloatArray, NDArray[np.int64], FloatArray]:
    """The edge lines anchored at (cols, rows) with gradient signs ``signs``: slope
    d col / d row, col0 at the anchor row, inliers, rms (px); see
    :func:`~bookbot_bt.perception.inclination.fit_edge_slopes`. Samples of the coarse
    search off the image read the nearest pixel on it, those of the refits read 0."""
    from bookbot_bt.perception.kernels.lines import fit_lines_kernel

    out: tuple[FloatArray, FloatArray, NDArray[np.int64], FloatArray] = fit_lines_kernel(
        np.ascontiguousarray(grad, np.float32),
        np.ascontiguousarray(cols, np.float64),
        np.ascontiguousarray(rows, np.float64),
        np.ascontiguousarray(signs, np.float64),
        _TAN,
        COARSE_OFFSETS,
        _TABLE_COLS,
        _TABLE_ROWS,
        FINE_ROWS,
    )
    return out
