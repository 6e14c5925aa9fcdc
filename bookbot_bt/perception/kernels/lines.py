"""The edge-line fit (:func:`bookbot_bt.perception.edge_lines.fit_lines`) as one kernel:
the coarse search of lines (angle x offset x row), then sub-pixel edge columns in every
row of a window around the line and least-squares lines through them, two rounds with
narrowing windows. The algorithm and its constants are described in
:mod:`bookbot_bt.perception.inclination`; this is its numpy form's arithmetic, per edge."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _pairwise(a: Any, lo: int, n: int) -> Any:
    """numpy's pairwise sum of ``a[lo:lo + n]`` for 1 <= n <= 128 (its add.reduce on a
    contiguous run, in the array's own type: eight partial sums, then the rest), so that
    a sum numpy took is the same here to the last bit. numpy halves longer runs
    recursively; no sum here is that long (a cached recursive kernel crashes numba)."""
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


@njit(cache=True, nogil=True)
def _sample(grad: Any, r: int, c: int) -> Any:
    """The gradient at integer pixel (r, c), 0 off the image."""
    h, w = grad.shape
    if r < 0 or r >= h or c < 0 or c >= w:
        return np.float32(0.0)
    return grad[r, c]


@njit(cache=True, nogil=True)
def fit_lines_kernel(
    grad: Any,
    cols: Any,
    rows: Any,
    signs: Any,
    tan: Any,
    offsets: Any,
    table_cols: Any,
    table_rows: Any,
    fine_rows: Any,
) -> Any:
    """slope, col0, inliers, rms (px) of the n edges' lines anchored at (cols, rows) with
    gradient signs ``signs`` (float64, n) on ``grad`` ((h, w) float32): the coarse lines'
    ``tan`` (angles) and column ``offsets`` (float64), their column offsets per angle,
    offset and row ``table_cols`` (int32) at rows ``table_rows`` (int32), and the refit's
    rows ``fine_rows`` (float64, m)."""
    n = cols.shape[0]
    h, w = grad.shape
    n_ang, n_off, n_rows = table_cols.shape
    m = fine_rows.shape[0]
    slope_out = np.empty(n)
    col0_out = np.empty(n)
    inliers_out = np.zeros(n, np.int64)
    rms_out = np.empty(n)
    line = np.empty(n_rows, np.float32)
    g = np.empty(7)
    edge_col = np.empty(m)
    peak = np.empty(m)
    pos = np.empty(m)
    use = np.zeros(m, np.bool_)
    prod = np.empty(m)
    w_dr = np.empty(m)
    resid = np.empty(m)
    for e in range(n):
        # the coarse search: the sum of the positive signed gradient over the line's rows
        # (samples off the image read the nearest pixel on it)
        base_c = np.int32(np.rint(cols[e]))
        base_r = np.int32(np.rint(rows[e]))
        sign32 = np.float32(signs[e])
        best = 0
        best_score = np.float32(0.0)
        for a in range(n_ang):
            for o in range(n_off):
                for j in range(n_rows):
                    r = min(max(base_r + table_rows[j], 0), h - 1)
                    c = min(max(base_c + table_cols[a, o, j], 0), w - 1)
                    v = grad[r, c] * sign32
                    line[j] = v if v > 0 else np.float32(0.0)
                s = _pairwise(line, 0, n_rows)
                k = a * n_off + o
                if k == 0 or s > best_score:
                    best, best_score = k, s
        slope = tan[best // n_off]
        col0 = cols[e] + offsets[best % n_off]
        sign = signs[e]
        inliers = 0
        rms = np.inf
        for half_window in (3, 2):
            size = 2 * half_window + 1
            for j in range(m):
                r = np.intp(np.rint(rows[e] + fine_rows[j]))
                centre = np.rint(col0 + slope * fine_rows[j])
                c0 = np.intp(centre) - half_window
                kbest = 0
                for q in range(size):
                    g[q] = np.float64(_sample(grad, r, c0 + q)) * sign
                    if g[q] > g[kbest]:
                        kbest = q
                k = min(max(kbest, 1), size - 2)
                left, mid, right = g[k - 1], g[k], g[k + 1]
                denom = left - 2 * mid + right
                shift = 0.5 * (left - right) / denom if denom < -1e-9 else 0.0
                shift = min(max(shift, -0.5), 0.5)
                edge_col[j] = (centre + np.float64(k - half_window)) + shift
                peak[j] = mid
                pos[j] = max(mid, 0.0)
            if m % 2 == 0:  # numpy's median: the two middle values' mean
                med = (_kth(pos, m // 2 - 1) + _kth(pos, m // 2)) / 2.0
            else:
                med = _kth(pos, m // 2)
            floor = 0.3 * max(med, 1.0)
            for j in range(m):
                use[j] = peak[j] > floor and peak[j] > 8.0
            new_slope, new_col0 = slope, col0
            for _ in range(2):
                count = 0
                row_sum = 0.0
                for j in range(m):
                    if use[j]:
                        count += 1
                        row_sum += fine_rows[j]  # integers: exact in any order
                    prod[j] = (1.0 if use[j] else 0.0) * edge_col[j]
                sw = max(np.float64(count), 1e-9)
                rm = row_sum / sw
                cm = _pairwise(prod, 0, m) / sw
                for j in range(m):
                    wj = 1.0 if use[j] else 0.0
                    dr = fine_rows[j] - rm
                    w_dr[j] = wj * dr
                    prod[j] = w_dr[j] * dr
                sxx = _pairwise(prod, 0, m)
                for j in range(m):
                    prod[j] = w_dr[j] * (edge_col[j] - cm)
                sxy = _pairwise(prod, 0, m)
                if count >= 6 and sxx > 1e-9:
                    new_slope = sxy / max(sxx, 1e-9)
                    new_col0 = cm - new_slope * rm
                else:
                    new_slope, new_col0 = slope, col0
                for j in range(m):
                    resid[j] = edge_col[j] - (new_col0 + new_slope * fine_rows[j])
                    use[j] = use[j] and abs(resid[j]) < 1.0
            slope, col0 = new_slope, new_col0
            inliers = 0
            for j in range(m):
                if use[j]:
                    inliers += 1
                    prod[j] = resid[j] ** 2
                else:
                    prod[j] = 0.0
            rms = np.sqrt(_pairwise(prod, 0, m) / max(inliers, 1))
        slope_out[e] = slope
        col0_out[e] = col0
        inliers_out[e] = inliers
        rms_out[e] = rms
    return slope_out, col0_out, inliers_out, rms_out
