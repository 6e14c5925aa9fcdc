"""The stripe's own passes per column (:func:`bookbot_bt.perception.stripe.extract_stripe`)
as kernels: the strongest track's row, the two clipped runs of a column
(:func:`bookbot_bt.perception.ghosts.brighter_clipped`), and the plateau's middle with the
centre window's levels. The rules and their constants are described in
:mod:`bookbot_bt.perception.stripe` and :mod:`bookbot_bt.perception.ghosts`; this is their
numpy forms' arithmetic, per column (float32 where numpy computed in float32: a Python
float times a float32 array stays float32)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def track_kernel(summed_t: Any, own: Any, centre: Any, track_rows: int, share: float) -> Any:
    """Per image column, the row of the strongest stripe: its own peak ``own`` of
    ``summed_t`` (float32, a row per image column), unless the peak within ``track_rows``
    of the neighbours' peak ``centre`` reaches ``share`` of it (numpy's argmax, the first
    maximum; the two peaks themselves are numpy's, whose SIMD search is faster)."""
    height = summed_t.shape[1]
    n = summed_t.shape[0]
    out = np.empty(n, np.intp)
    half = np.float32(share)
    for c in range(n):
        first = min(max(centre[c] - track_rows, 0), height - 1)
        best, local = summed_t[c, first], first
        for d in range(-track_rows + 1, track_rows + 1):
            r = min(max(centre[c] + d, 0), height - 1)
            if summed_t[c, r] > best:
                best, local = summed_t[c, r], r
        mine = own[c]
        out[c] = local if summed_t[c, local] >= half * summed_t[c, mine] else mine
    return out


@njit(cache=True, nogil=True)
def clipped_pairs_kernel(
    laser: Any,
    signal: Any,
    rows: Any,
    cols: Any,
    full_scale: int,
    sat_run: int,
    max_run: int,
    min_signal: int,
) -> Any:
    """Per column of ``cols`` whose row ``rows`` is saturated and that holds at least two
    runs' worth of saturated pixels: its two widest lit clipped runs (at least ``sat_run``
    and at most ``max_run`` rows, ``signal`` reaching ``min_signal`` at their middle), the
    upper one's width minus the lower one's, and each run's first, last and middle row.
    Returns (pair (n,) bool, diff (n,) float64 (NaN without a pair), runs (n, 6) int64:
    upper first, last, middle, lower first, last, middle)."""
    height = laser.shape[0]
    n = cols.shape[0]
    pair = np.zeros(n, np.bool_)
    diff = np.full(n, np.nan)
    runs = np.zeros((n, 6), np.int64)
    for i in range(n):
        c = cols[i]
        at = min(max(rows[i], 0), height - 1)
        if laser[at, c] < full_scale:
            continue
        count = 0
        for r in range(height):
            if laser[r, c] >= full_scale:
                count += 1
        if count < 2 * sat_run:
            continue
        # the widest two lit runs, ties to the upper one (numpy's stable sort)
        w0, w1 = -1.0, -1.0
        f0, l0, f1, l1 = 0, 0, 0, 0
        found = 0
        r = 0
        while r < height:
            if laser[r, c] < full_scale:
                r += 1
                continue
            first = r
            while r < height and laser[r, c] >= full_scale:
                r += 1
            last = r - 1
            length = last - first + 1
            if length < sat_run:
                continue
            above = np.float64(laser[min(max(first - 1, 0), height - 1), c])
            below = np.float64(laser[min(max(last + 1, 0), height - 1), c])
            floor = min(above, below)
            span = max(full_scale - floor, 1.0)
            width = length + min(max((above - floor) / span, 0.0), 1.0)
            width = width + min(max((below - floor) / span, 0.0), 1.0)
            middle = (first + last) // 2
            if signal[middle, c] < min_signal or length > max_run:
                continue
            found += 1
            if found == 1 or width > w0:
                w1, f1, l1 = w0, f0, l0
                w0, f0, l0 = width, first, last
            elif found == 2 or width > w1:
                w1, f1, l1 = width, first, last
        if found < 2:
            continue
        if f0 < f1:
            uw, uf, ul, lw, lf, ll = w0, f0, l0, w1, f1, l1
        else:
            uw, uf, ul, lw, lf, ll = w1, f1, l1, w0, f0, l0
        pair[i] = True
        diff[i] = uw - lw
        runs[i, 0], runs[i, 1], runs[i, 2] = uf, ul, (uf + ul) // 2
        runs[i, 3], runs[i, 4], runs[i, 5] = lf, ll, (lf + ll) // 2
    return pair, diff, runs


@njit(cache=True, nogil=True)
def window_kernel(
    laser: Any,
    signal: Any,
    plain: Any,
    summed_t: Any,
    peak_rows: Any,
    threshold: int,
    with_plain: bool,
    plateau_rows: int,
    plateau_share: float,
    half_window: int,
    min_diff: float,
    min_ratio: float,
    burnt_level: float,
) -> Any:
    """Per image column (``peak_rows`` its strongest row): the row moved to the middle of
    its flat top (rows within ``plateau_rows`` whose 5-row sum reaches ``plateau_share``
    of the peak's), the centre window's first row, the laser frame's peak there, whether
    the fixed levels find a stripe (the peak reaches ``threshold``, or the laser's share
    does (with the laser-off frame ``plain``,
    else the cover's level beside the stripe in the same column)), the contrast, whether
    the cover is burnt out, and the window's signal (the laser's share, or the laser frame
    over the cover's level): (rows, lo, peak, found, contrast, burnt, win (window, width))."""
    height, width = laser.shape
    size = 2 * half_window + 1
    rows = np.empty(width, np.intp)
    lo = np.empty(width, np.intp)
    peak = np.empty(width)
    found = np.zeros(width, np.bool_)
    contrast = np.empty(width)
    burnt = np.zeros(width, np.bool_)
    win = np.empty((size, width))
    share = np.float32(plateau_share)
    for c in range(width):
        p = peak_rows[c]
        top = summed_t[c, p]
        level = share * top
        up = 0
        for j in range(1, plateau_rows + 1):
            if summed_t[c, min(max(p - j, 0), height - 1)] >= level:
                up += 1
            else:
                break
        down = 0
        for j in range(1, plateau_rows + 1):
            if summed_t[c, min(max(p + j, 0), height - 1)] >= level:
                down += 1
            else:
                break
        p = min(max(p + (down - up) // 2, 0), height - 1)
        rows[c] = p
        start = min(max(p - half_window, 0), height - size)
        lo[c] = start
        best = laser[start, c]
        for o in range(1, size):
            best = max(best, laser[start + o, c])
        peak[c] = np.float64(best)
        if with_plain:
            d_max, r_max, p_max = -np.inf, -np.inf, 0
            for o in range(size):
                d = np.float64(signal[start + o, c])
                q = plain[start + o, c]
                ratio = d / max(np.float64(q), 8.0)
                win[o, c] = ratio
                d_max = max(d_max, d)
                r_max = max(r_max, ratio)
                p_max = max(p_max, q)
            contrast[c] = d_max
            burnt[c] = p_max >= burnt_level
        else:
            above = 0.0
            below = 0.0
            for j in range(half_window + 2, half_window + 6):
                above += np.float64(laser[min(max(p - j, 0), height - 1), c])
                below += np.float64(laser[min(max(p + j, 0), height - 1), c])
            background = max(above / 4.0, below / 4.0)
            d_max, r_max = -np.inf, -np.inf
            for o in range(size):
                d = max(np.float64(laser[start + o, c]) - background, 0.0)
                win[o, c] = d
                d_max = max(d_max, d)
                r_max = max(r_max, d / max(background, 8.0))
            contrast[c] = d_max
            burnt[c] = background >= burnt_level
        found[c] = peak[c] >= threshold or (d_max >= min_diff and r_max >= min_ratio)
    return rows, lo, peak, found, contrast, burnt, win
