"""The stripe's points cut into surfaces (:func:`bookbot_bt.perception.boundaries.
split_surfaces`) as one kernel: the points' depth noise, the cuts at gaps and depth steps,
at grooves and at corners. The rules and their constants are described in
:mod:`bookbot_bt.perception.boundaries`; this is its numpy form's arithmetic, value by
value (the corners' recursion as a stack, the same order of pieces)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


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
def _noise(x: Any, half: int) -> Any:
    """Per point, 1.4826 times the median over 2 ``half`` + 1 neighbours (the ends
    repeated) of the second differences' size, over sqrt(1.5)."""
    n = x.shape[0]
    out = np.zeros(n)
    if n < 3:
        return out
    d2 = np.empty(n)
    for i in range(1, n - 1):
        d2[i] = abs(x[i] - 0.5 * (x[i - 1] + x[i + 1]))
    d2[0] = d2[1]
    d2[n - 1] = d2[n - 2]
    size = 2 * half + 1
    window = np.empty(size)
    root = np.sqrt(1.5)
    for i in range(n):
        for k in range(size):
            window[k] = d2[min(max(i - half + k, 0), n - 1)]
        out[i] = 1.4826 * _kth(window, half) / root
    return out


@njit(cache=True, nogil=True)
def _search(a: Any, lo: int, n: int, shift: float, right: bool) -> Any:
    """numpy's ``np.searchsorted(a[lo:lo + n], a[lo:lo + n] + shift, side)``, its binary
    search step by step: each key's search starts from the previous key's bounds (as
    numpy's does), so the indices are numpy's even where the run is not sorted (a noisy
    run's y can step back)."""
    out = np.empty(n, np.int64)
    min_idx, max_idx = 0, n
    last = a[lo] + shift
    for k in range(n):
        key = a[lo + k] + shift
        if (last <= key) if right else (last < key):
            max_idx = n
        else:
            min_idx = 0
            max_idx = max_idx + 1 if max_idx < n else n
        last = key
        while min_idx < max_idx:
            mid = min_idx + ((max_idx - min_idx) >> 1)
            v = a[lo + mid]
            if (v <= key) if right else (v < key):
                min_idx = mid + 1
            else:
                max_idx = mid
        out[k] = min_idx
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _corner(x: Any, y: Any, neg_y: Any, noise: Any, start: int, stop: int, limits: Any) -> int:
    """Where the surface ``start:stop`` turns a corner (an index into it), or -1. Slopes
    over a zero lateral distance are IEEE's inf or NaN, as numpy's (such a turn is no
    corner unless infinite)."""
    span, turn_min, flat_slope, sigmas = limits[0], limits[1], limits[2], limits[3]
    n = stop - start
    if n < int(limits[7]):
        return -1
    best = -1.0
    cut = 0
    found = False
    right = _search(neg_y, start, n, span, False)
    left = _search(neg_y, start, n, -span, True)
    for i in range(n):
        r = min(max(right[i], 0), n - 1)
        q = min(max(left[i] - 1, 0), n - 1)
        if not (r > i and q < i):
            continue
        xi, yi = x[start + i], y[start + i]
        s_left = (xi - x[start + q]) / (y[start + q] - yi)
        s_right = (x[start + r] - xi) / (yi - y[start + r])
        turn = abs(s_right - s_left)
        a, b = abs(s_left), abs(s_right)
        least = np.nan if np.isnan(a) or np.isnan(b) else min(a, b)
        if not least < flat_slope:
            continue
        if not turn > max(turn_min, sigmas * 2.45 * noise[start + i] / span):
            continue
        if not found or turn > best:
            best, cut, found = turn, i, True
    if not found or cut < 2 or cut > n - 3:
        return -1
    return cut


@njit(cache=True, nogil=True)
def surfaces_kernel(x: Any, y: Any, step_m: float, depth_step_m: float, limits: Any) -> Any:
    """The surfaces of y-sorted (descending) points (depths ``x``, lateral ``y``): their
    (start, stop) slices, (k, 2) int64. ``limits``: the corners' span (m), least turn,
    flat slope, the noise sigmas, the grooves' span (m) and least depth (m), the least
    points of a groove's and a corner's search, the noise's half window."""
    n = x.shape[0]
    out = np.zeros((max(2 * n, 1), 2), np.int64)
    k = 0
    if n == 0:
        return out[:0]
    sigmas = limits[3]
    groove_span, groove_depth = limits[4], limits[5]
    groove_points, corner_points = int(limits[6]), int(limits[7])
    noise = _noise(x, int(limits[8]))
    neg_y = -y
    root2 = np.sqrt(2.0)
    stack = np.empty((n + 1, 2), np.int64)
    start = 0
    for i in range(n + 1):
        if i < n and i > 0:
            dy = -(y[i] - y[i - 1])
            dx = abs(x[i] - x[i - 1])
            step = max(depth_step_m, sigmas * root2 * max(noise[i], noise[i - 1]))
            if not (dy >= step_m or dx >= step):
                continue
        elif i == 0:
            continue
        stop = i
        # the run start:stop
        lo, hi = x[start], x[start]
        for j in range(start, stop):
            lo = min(lo, x[j])
            hi = max(hi, x[j])
        if stop - start < corner_points or hi - lo < groove_depth:
            out[k, 0], out[k, 1] = start, stop
            k += 1
            start = stop
            continue
        # grooves: each run of groove points cut at its deepest point
        m = stop - start
        pieces = np.empty((m + 1, 2), np.int64)
        n_pieces = 0
        if m < groove_points:
            pieces[0, 0], pieces[0, 1] = start, stop
            n_pieces = 1
        else:
            prev = start
            in_run = False
            deepest = 0.0
            at = 0
            right = _search(neg_y, start, m, groove_span, False)
            left = _search(neg_y, start, m, -groove_span, True)
            for j in range(m + 1):
                groove = False
                bump = 0.0
                if j < m:
                    r = right[j]
                    q = left[j] - 1
                    valid = r < m and q >= 0
                    r = min(max(r, 0), m - 1)
                    q = min(max(q, 0), m - 1)
                    bump = x[start + j] - 0.5 * (x[start + r] + x[start + q])
                    groove = valid and bump > max(groove_depth, sigmas * 1.22 * noise[start + j])
                if groove:
                    if not in_run or bump > deepest:
                        deepest, at = bump, j
                    in_run = True
                elif in_run:
                    # the deepest point belongs to neither face
                    if start + at > prev:
                        pieces[n_pieces, 0], pieces[n_pieces, 1] = prev, start + at
                        n_pieces += 1
                    prev = start + at + 1
                    in_run = False
            if stop > prev:
                pieces[n_pieces, 0], pieces[n_pieces, 1] = prev, stop
                n_pieces += 1
        # corners: each piece split where it turns, depth first, left before right
        for p in range(n_pieces):
            top = 0
            stack[0, 0], stack[0, 1] = pieces[p, 0], pieces[p, 1]
            top = 1
            while top > 0:
                top -= 1
                a, b = stack[top, 0], stack[top, 1]
                cut = _corner(x, y, neg_y, noise, a, b, limits)
                if cut < 0:
                    out[k, 0], out[k, 1] = a, b
                    k += 1
                    continue
                stack[top, 0], stack[top, 1] = a + cut, b  # the right part after the left
                stack[top + 1, 0], stack[top + 1, 1] = a, a + cut
                top += 2
        start = stop
    return out[:k]
