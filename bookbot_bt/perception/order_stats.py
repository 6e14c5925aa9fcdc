"""Order statistics and clamping at a fraction of numpy's call cost on small arrays.

The median by partition gives ``np.median``'s result on finite (or infinite, never NaN)
values. ``np.median`` sorts through a general reduction machinery whose fixed cost (tens
of microseconds a call) dominates on arrays of tens of values, and the pipeline takes
hundreds of such medians per frame pair. One partition at the middle index (two for an
even count, their mean as ``np.median`` takes it) gives the same value exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def median(values: Any, axis: int | None = None, *, keepdims: bool = False) -> Any:
    """The median of ``values`` (over all of them, or along ``axis``), as ``np.median``
    gives it for values without NaN (a NaN is not propagated: it sorts last)."""
    array = np.asarray(values)
    if not np.issubdtype(array.dtype, np.floating):
        array = array.astype(np.float64)
    ndim = array.ndim
    if axis is None:
        array = array.ravel()
        axis = 0
        whole = True
    else:
        whole = False
    axis = axis % array.ndim
    n = array.shape[axis]
    if n == 0:
        raise ValueError("median of an empty array")
    half = n // 2
    if n % 2:
        part = np.partition(array, half, axis=axis)
        out = np.take(part, [half], axis=axis)
    else:
        part = np.partition(array, (half - 1, half), axis=axis)
        lo = np.take(part, [half - 1], axis=axis)
        hi = np.take(part, [half], axis=axis)
        out = (lo + hi) / array.dtype.type(2)
    if keepdims:
        return out.reshape((1,) * ndim) if whole else out
    squeezed = np.squeeze(out, axis=axis)
    return squeezed[()] if squeezed.ndim == 0 else squeezed


def clamp(values: Any, lo: Any, hi: Any) -> Any:
    """``np.clip(values, lo, hi)`` (the same values and type, NaN kept) as two ufunc
    calls: ``np.clip``'s dispatch costs several times theirs on the pipeline's small
    arrays, and it is called about a hundred times per frame pair."""
    return np.minimum(np.maximum(values, lo), hi)
