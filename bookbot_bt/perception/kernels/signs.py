"""The edges' gradient signs (:func:`bookbot_bt.perception.inclination.edge_signs`) as one
kernel: per edge, the mean over the rows around the stripe of the Sobel response summed
over the columns either side, in float32 and numpy's pairwise order as numpy sums them.
The rule and its constants are described in :mod:`bookbot_bt.perception.inclination`."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _pairwise(a: Any, lo: int, n: int) -> Any:
    """numpy's pairwise sum of ``a[lo:lo + n]`` for 1 <= n <= 128 (its add.reduce on a
    contiguous run, in the array's own type: eight partial sums, then the rest)."""
    if n < 8:
        res = a[lo]
        for i in range(1, n):
            res += a[lo + i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    end = n - n % 8
    while i < end:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True, nogil=True)
def _index(value: float) -> int:
    """numpy's ``np.rint(value).astype(np.intp)``: a NaN or a value out of range casts
    to the lowest integer (which every clamp here takes to 0)."""
    if abs(value) < 2.0**62:
        return int(np.rint(value))
    return -(2**62)


@njit(cache=True, nogil=True)
def signs_kernel(
    grad: Any,
    cols: Any,
    rows: Any,
    inside: Any,
    row_offsets: Any,
    half_cols: int,
    min_contrast: float,
) -> Any:
    """Per edge at (``cols``, ``rows``) (float64), ``inside`` (+1 or -1) unless the mean
    over ``row_offsets`` of the gradient (float32, clamped to the image) summed over the
    2 ``half_cols`` + 1 columns around the edge, over 8, times ``inside`` is below
    ``-min_contrast``; then its opposite."""
    h, w = grad.shape
    n = cols.shape[0]
    m = row_offsets.shape[0]
    width = 2 * half_cols + 1
    out = np.empty(n)
    across = np.empty(width, np.float32)
    along = np.empty(m, np.float32)
    for e in range(n):
        r0 = _index(rows[e])
        c0 = _index(cols[e])
        for j in range(m):
            r = min(max(r0 + row_offsets[j], 0), h - 1)
            for k in range(width):
                c = min(max(c0 - half_cols + k, 0), w - 1)
                across[k] = grad[r, c]
            along[j] = _pairwise(across, 0, width)
        mean = np.float32(np.float64(_pairwise(along, 0, m)) / np.float64(m))
        step = mean / np.float32(8.0)
        sign = inside[e]
        out[e] = -sign if step * sign < -min_contrast else sign
    return out
