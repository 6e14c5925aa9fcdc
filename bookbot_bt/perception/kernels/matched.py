"""The matched filter's prominence over its noise
(:func:`bookbot_bt.perception.matched.stripe_snr`), one width of the bank at a time, as
one kernel: the column box on the noise's sampled rows and at the stripe's pixels, the
noise's medians per block of columns, the prominences and the test of the column's own.
The filter and its constants are described in :mod:`bookbot_bt.perception.matched`; this
is its numpy and OpenCV forms' arithmetic: the five columns' sum in double precision
(exact: float32 values of a few hundred grey levels at most), scaled by 1 / 5 and rounded
to float32 as OpenCV's box filter does, and the noise scaled in float32 as numpy does."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def _reflect(c: int, width: int) -> int:
    """OpenCV's BORDER_REFLECT (fedcba|abcdef) for a column at most one width off."""
    if c < 0:
        return -c - 1
    if c >= width:
        return 2 * width - c - 1
    return c


@njit(cache=True, nogil=True, inline="always")
def _wide(own: Any, r: int, c: int, match_cols: int) -> Any:
    """The matched filter at pixel (r, c): ``own`` averaged over ``match_cols`` columns."""
    width = own.shape[1]
    half = match_cols // 2
    total = 0.0
    for k in range(-half, half + 1):
        total += np.float64(own[r, _reflect(c + k, width)])
    return np.float32(total * (1.0 / match_cols))


@njit(cache=True, nogil=True)
def _kth(values: Any, k: int) -> Any:
    """The k-th smallest of ``values`` (no NaN; reordered in place): Wirth's selection,
    the value numpy's partition puts at k."""
    lo, hi = 0, values.shape[0] - 1
    while lo < hi:
        x = values[k]
        i, j = lo, hi
        while True:
            while values[i] < x:
                i += 1
            while x < values[j]:
                j -= 1
            if i <= j:
                values[i], values[j] = values[j], values[i]
                i += 1
                j -= 1
            if i > j:
                break
        if j < k:
            lo = i
        if k < i:
            hi = j
    return values[k]


@njit(cache=True, nogil=True, inline="always")
def _sampled(own: Any, r: int, c: int, wide: bool, match_cols: int) -> Any:
    """The absolute response at (r, c): the row box ``own`` itself, or the matched filter."""
    if wide:
        return abs(_wide(own, r, c, match_cols))
    return abs(own[r, c])


@njit(cache=True, nogil=True)
def _block_noise(
    own: Any,
    wide: bool,
    row_step: int,
    block_cols: int,
    col_step: int,
    match_cols: int,
    mad_to_sigma: float,
    min_sigma: float,
) -> Any:
    """Per column, the robust sigma of the absolute response (``own``, or the matched
    filter where ``wide``) on every ``row_step``-th row: the median of every
    ``col_step``-th column of its block's values (the upper middle one), the columns
    left over after the last whole block with the last block's by numpy's median; times
    ``mad_to_sigma`` in float32, at least ``min_sigma``; float64. Only the pixels the
    medians read are computed."""
    height, width = own.shape
    n_rows = (height + row_step - 1) // row_step
    blocks = max(width // block_cols, 1)
    size = min(block_cols, width)
    picked_cols = (size + col_step - 1) // col_step
    bufs = np.empty((blocks, n_rows * picked_cols), np.float32)
    half = match_cols // 2
    padded = np.empty(width + 2 * half)  # one sampled row, borders reflected, in double
    scale_box = 1.0 / match_cols
    for i in range(n_rows):
        r = i * row_step
        if wide:
            for c in range(width):
                padded[half + c] = own[r, c]
            for k in range(half):
                padded[half - 1 - k] = own[r, k]
                padded[half + width + k] = own[r, width - 1 - k]
        for b in range(blocks):
            k = i * picked_cols
            for j in range(0, size, col_step):
                c = b * size + j
                if wide:
                    total = 0.0
                    for q in range(match_cols):
                        total += padded[c + q]
                    bufs[b, k] = abs(np.float32(total * scale_box))
                else:
                    bufs[b, k] = abs(own[r, c])
                k += 1
    per_col = np.empty(width, np.float32)
    for b in range(blocks):
        sigma = _kth(bufs[b], bufs.shape[1] // 2)
        for j in range(size):
            per_col[b * size + j] = sigma
    if width > blocks * size:  # the columns left over join the last block's estimate
        start = (blocks - 1) * size
        rest = np.empty(n_rows * (width - start), np.float32)
        k = 0
        for i in range(n_rows):
            for c in range(start, width):
                rest[k] = _sampled(own, i * row_step, c, wide, match_cols)
                k += 1
        if k % 2:
            med = _kth(rest, k // 2)
        else:
            low = _kth(rest, k // 2 - 1)
            med = (low + _kth(rest, k // 2)) / np.float32(2.0)
        for j in range(start, width):
            per_col[j] = med
    out = np.empty(width)
    scale = np.float32(mad_to_sigma)
    floor = np.float32(min_sigma)
    for j in range(width):
        out[j] = np.float64(max(per_col[j] * scale, floor))
    return out


@njit(cache=True, nogil=True)
def snr_kernel(
    own: Any,
    at: Any,
    cols: Any,
    inside: Any,
    best: Any,
    row_step: int,
    col_step: int,
    block_cols: int,
    match_cols: int,
    mad_to_sigma: float,
    min_sigma: float,
    own_snr: float,
    own_share: float,
) -> Any:
    """``best`` (float64, per column of ``cols``) raised to the matched filter's
    prominence over its noise where the column's own prominence (``own``: the row box of
    the difference over the band, float32) passes; ``at`` (3, n) holds the stripe's row
    and its flanks' in the band, ``inside`` whether the flanks lie in it."""
    noise_own = _block_noise(
        own, False, row_step, block_cols, col_step, match_cols, mad_to_sigma, min_sigma
    )
    noise_wide = _block_noise(
        own, True, row_step, block_cols, col_step, match_cols, mad_to_sigma, min_sigma
    )
    out = best.copy()
    for j in range(cols.shape[0]):
        c = cols[j]
        r0, r1, r2 = at[0, j], at[1, j], at[2, j]
        own_prom = np.float64(own[r0, c]) - 0.5 * (np.float64(own[r1, c]) + np.float64(own[r2, c]))
        wide_prom = np.float64(_wide(own, r0, c, match_cols)) - 0.5 * (
            np.float64(_wide(own, r1, c, match_cols)) + np.float64(_wide(own, r2, c, match_cols))
        )
        snr = wide_prom / noise_wide[c]
        alone = own_prom >= own_snr * noise_own[c] and own_prom >= own_share * wide_prom
        out[j] = max(out[j], snr if alone and inside[j] else 0.0)
    return out


@njit(cache=True, nogil=True)
def _median(values: Any) -> Any:
    """The median of ``values`` (float64, no NaN; reordered in place) as
    0.5 * (lower + upper middle), as numpy's sort-based forms take it."""
    n = values.shape[0]
    return 0.5 * (_kth(values, (n - 1) // 2) + _kth(values, n // 2))


@njit(cache=True, nogil=True)
def _long_runs(mask: Any, bridge: int, min_run: int, values: Any, min_median: float) -> Any:
    """The columns of ``mask`` in runs (gaps of up to ``bridge`` columns bridged) of at
    least ``min_run`` columns whose ``values``' median reaches ``min_median`` (-inf: any)."""
    n = mask.shape[0]
    out = np.zeros(n, np.bool_)
    idx = np.nonzero(mask)[0]
    m = idx.shape[0]
    start = 0
    while start < m:
        stop = start + 1
        while stop < m and idx[stop] - idx[stop - 1] <= bridge + 1:
            stop += 1
        if stop - start >= min_run:
            ok = True
            if min_median > -np.inf:
                run_values = np.empty(stop - start)
                for k in range(start, stop):
                    run_values[k - start] = values[idx[k]]
                ok = _median(run_values) >= min_median
            if ok:
                for k in range(start, stop):
                    out[idx[k]] = True
        start = stop
    return out


@njit(cache=True, nogil=True)
def faint_kernel(
    snr: Any,
    contrast: Any,
    strong: Any,
    faint_low: float,
    faint_snr: float,
    bridge: int,
    min_run: int,
    local_cols: int,
    local_share: float,
) -> Any:
    """The columns found only by the matched filter
    (:func:`bookbot_bt.perception.matched.faint_columns`): faint runs of their own, and
    faint columns of about their strong neighbours' contrast in runs with them."""
    n = snr.shape[0]
    low = np.empty(n, np.bool_)
    for j in range(n):
        low[j] = (not strong[j]) and snr[j] >= faint_low
    out = _long_runs(low, bridge, min_run, snr, faint_snr)
    similar = np.zeros(n, np.bool_)
    near = np.empty(2 * local_cols + 1)
    for j in range(n):
        if not low[j]:
            continue
        count = 0
        for c in range(max(j - local_cols, 0), min(j + local_cols + 1, n)):
            if strong[c] and np.isfinite(contrast[c]):
                near[count] = contrast[c]
                count += 1
        local = _median(near[:count]) if count else np.inf
        similar[j] = contrast[j] >= local_share * local
    both = np.empty(n, np.bool_)
    for j in range(n):
        both[j] = strong[j] or similar[j]
    joined = _long_runs(both, bridge, min_run, snr, -np.inf)
    for j in range(n):
        if joined[j] and similar[j]:
            out[j] = True
    return out
