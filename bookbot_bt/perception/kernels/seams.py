"""The seams' evidence (:func:`bookbot_bt.perception.seams.face_evidence`) as two kernels:
the stretch means of the sampled lines, their valleys and steps, each face's robust noise
per stretch and the responses in noise sigmas (one pass over every face of a frame); and
the stripe's dent and break at candidate places of one face. The rules and their
constants are described in :mod:`bookbot_bt.perception.seams`; this is its numpy form's
arithmetic, value by value (numpy sums along the stretch's rows one row after another, in
float32 as the samples are)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _median_sorted(values: Any, n: int) -> Any:
    """The median of the first ``n`` values of a sorted array as the numpy form (the
    median of the finite values of a row) takes it: the mean of the two middle ones."""
    lo = values[(n - 1) // 2]
    hi = values[n // 2]
    return 0.5 * (lo + hi)


@njit(cache=True, nogil=True)
def _robust_sigma(values: Any, floor: float) -> Any:
    """1.4826 times the median absolute deviation of the finite ``values``, at least
    ``floor`` (``seams._robust_sigma`` on one row)."""
    n = values.shape[0]
    finite = np.empty(n)
    m = 0
    for j in range(n):
        if np.isfinite(values[j]):
            finite[m] = values[j]
            m += 1
    if m == 0:
        return max(1.4826 * floor, floor)
    ordered = np.sort(finite[:m])
    med = _median_sorted(ordered, m)
    dev = np.empty(m)
    for j in range(m):
        dev[j] = abs(ordered[j] - med)
    mad = _median_sorted(np.sort(dev), m)
    return max(1.4826 * mad, floor)


@njit(cache=True, nogil=True)
def maps_kernel(cols: Any, rows: Any, slopes: Any, offsets: Any, row0: int) -> Any:
    """The remap's maps of the lines sampled: per row offset (float32) and line through
    (``cols``, ``rows``) of ``slopes`` (float64), the column and the band's row, rounded
    to float32 as numpy's ``astype`` does. Returns (mapx, mapy) (offsets, lines)."""
    m, n = offsets.shape[0], cols.shape[0]
    mapx = np.empty((m, n), np.float32)
    mapy = np.empty((m, n), np.float32)
    for k in range(m):
        o = np.float64(offsets[k])
        for i in range(n):
            mapx[k, i] = np.float32(cols[i] + slopes[i] * o)
            mapy[k, i] = np.float32(rows[i] + o - row0)
    return mapx, mapy


@njit(cache=True, nogil=True)
def evidence_kernel(
    values: Any,
    groups: Any,
    bounds: Any,
    width: int,
    reach: int,
    floor_v: float,
    floor_s: float,
    line_sigmas: float,
    step_sigmas: float,
) -> Any:
    """The seam responses of every face.

    ``values`` (rows sampled, columns) float32: the remapped lines, negative or NaN off
    the image;
    ``groups`` (stretches + 1) int64: the stretches' first rows; ``bounds`` (faces + 1)
    int64: each face's first column. Per face of m columns, its m - 2 ``width`` centres
    (the centres of face f start at ``bounds[f] - 2 width f``). Returns (z_v, z_raw, z_s)
    (stretches, centres) float64, ``on`` (centres) int64 (the stretches on the image) and
    ``maybe`` (centres) bool (lines in all stretches but one, or a step of one sign in all
    of them, on at least four stretches: where the stripe's dent is asked)."""
    segments = groups.shape[0] - 1
    n_cols = values.shape[1]
    faces = bounds.shape[0] - 1
    # the stretches' means per column (numpy: nansum in float32 row by row, over count)
    prof = np.full((segments, n_cols), np.nan)
    total = np.zeros(n_cols, np.float32)
    count = np.zeros(n_cols, np.int64)
    for k in range(segments):
        g0, g1 = groups[k], groups[k + 1]
        need = (g1 - g0) // 2
        total[:] = 0.0
        count[:] = 0
        for r in range(g0, g1):  # along memory; each column still sums its rows in order
            for c in range(n_cols):
                v = values[r, c]
                if v >= 0 and np.isfinite(v):  # negative: off the image
                    total[c] += v
                    count[c] += 1
        for c in range(n_cols):
            if count[c] >= need:
                prof[k, c] = np.float64(total[c]) / np.float64(max(count[c], 1))
    n_centres = n_cols - 2 * width * faces
    z_v = np.full((segments, n_centres), np.nan)
    z_raw = np.full((segments, n_centres), np.nan)
    z_s = np.full((segments, n_centres), np.nan)
    on = np.zeros(n_centres, np.int64)
    maybe = np.zeros(n_centres, np.bool_)
    w = width
    for f in range(faces):
        a, b = bounds[f], bounds[f + 1]
        m = b - a - 2 * w
        out0 = a - 2 * w * f
        valley = np.empty(m)
        step = np.empty(m)
        for k in range(segments):
            for j in range(m):
                left = prof[k, a + j]
                right = prof[k, a + j + 2 * w]
                valley[j] = 0.5 * (left + right) - prof[k, a + j + w]
                step[j] = right - left
            sigma_v = _robust_sigma(valley, floor_v)
            sigma_s = _robust_sigma(step, floor_s)
            for j in range(m):
                z_raw[k, out0 + j] = valley[j] / sigma_v
                z_s[k, out0 + j] = step[j] / sigma_s
            # the largest response within ``reach`` columns (finite ones only)
            for j in range(m):
                z = z_raw[k, out0 + j]
                if not np.isfinite(z):
                    continue
                best = z
                for d in range(1, reach + 1):
                    if j - d >= 0:
                        other = z_raw[k, out0 + j - d]
                        if np.isfinite(other) and other > best:
                            best = other
                    if j + d < m:
                        other = z_raw[k, out0 + j + d]
                        if np.isfinite(other) and other > best:
                            best = other
                z_v[k, out0 + j] = best
        for j in range(m):
            count_on = 0
            lines = 0
            up = 0
            down = 0
            for k in range(segments):
                if np.isfinite(prof[k, a + j + w]):
                    count_on += 1
                if z_v[k, out0 + j] >= line_sigmas:
                    lines += 1
                if z_s[k, out0 + j] >= step_sigmas:
                    up += 1
                if z_s[k, out0 + j] <= -step_sigmas:
                    down += 1
            on[out0 + j] = count_on
            steps = up == count_on or down == count_on
            maybe[out0 + j] = count_on >= 4 and (lines >= count_on - 1 or steps)
    return z_v, z_raw, z_s, on, maybe


@njit(cache=True, nogil=True)
def _median(values: Any) -> Any:
    """``order_stats.median`` of a non-empty float64 array (no NaN; -inf allowed)."""
    ordered = np.sort(values)
    n = ordered.shape[0]
    if n % 2:
        return ordered[n // 2]
    return (ordered[n // 2 - 1] + ordered[n // 2]) / 2.0


@njit(cache=True, nogil=True)
def dents_kernel(
    x: Any,
    y: Any,
    x0: float,
    slope: float,
    y_mid: float,
    y_seam: Any,
    near_m: float,
    ring_lo_m: float,
    ring_hi_m: float,
    touch_m: float,
    sigma_floor: float,
) -> Any:
    """Per candidate ``y_seam``: the stripe's dent in noise sigmas (the largest residual
    of the face's points within ``near_m`` beyond the median of those ``ring_lo_m`` to
    ``ring_hi_m`` away) and whether it breaks there (no point within ``touch_m``)."""
    n = y.shape[0]
    resid = np.empty(n)
    for i in range(n):
        resid[i] = x[i] - (x0 + slope * (y[i] - y_mid))
    centre = _median(resid)
    dev = np.empty(n)
    for i in range(n):
        dev[i] = abs(resid[i] - centre)
    sigma = max(1.4826 * _median(dev), sigma_floor)
    m = y_seam.shape[0]
    dz = np.zeros(m)
    gap = np.zeros(m, np.bool_)
    ring = np.empty(n)
    for k in range(m):
        ys = y_seam[k]
        top = -np.inf
        any_near = False
        touch = False
        n_ring = 0
        for i in range(n):
            d = abs(y[i] - ys)
            if d < near_m:
                if not any_near or resid[i] > top:
                    top = resid[i]
                any_near = True
            if d > ring_lo_m and d < ring_hi_m:
                ring[n_ring] = resid[i]
                n_ring += 1
            if d < touch_m:
                touch = True
        if not any_near:
            gap[k] = True
            continue
        base = _median(ring[:n_ring]) if n_ring else 0.0
        dz[k] = (top - base) / sigma
        gap[k] = not touch
    return dz, gap


@njit(cache=True, nogil=True)
def decide_kernel(
    z_v: Any,
    z_raw: Any,
    z_s: Any,
    on: Any,
    dent_z: Any,
    broken: Any,
    y: Any,
    centre: Any,
    y_first: float,
    y_last: float,
    end_left: float,
    end_right: float,
    width_px: int,
    limits: Any,
) -> Any:
    """Per candidate column of one face: the evidence of an accepted seam (0 where
    none), the line's score, and its weakest and median stretch (``seams._decide``'s
    rules, value by value; numpy sums the stretches one after another); the weak and
    either kinds keep ``end_left`` / ``end_right`` (m) clear of the face's ends (at
    ``y_first`` / ``y_last``). ``limits``: line, step, dent, weak line, weak step, either,
    either mean sigmas, (unused), the border's clearance (px), the stretches."""
    line_s, step_s, dent_s = limits[0], limits[1], limits[2]
    weak_line_s, weak_step_s = limits[3], limits[4]
    either_s, either_mean_s, border_px = limits[5], limits[6], limits[8]
    segments = int(limits[9])
    rows, m = z_v.shape
    evidence = np.zeros(m)
    score = np.zeros(m)
    zmin = np.empty(m)
    zmed = np.empty(m)
    v_sorted = np.empty(rows)
    s_sorted = np.empty(rows)
    for j in range(m):
        lines = 0
        up = 0
        down = 0
        total = 0.0
        low = np.inf
        low_s = np.inf
        count_v = 0
        sum_v = 0.0
        pos = True
        neg = True
        for k in range(rows):
            v = z_v[k, j]
            s = z_s[k, j]
            raw = z_raw[k, j]
            part = 0.0 if np.isnan(raw) else min(max(raw, -2.0), 8.0)
            total = part if k == 0 else total + part
            fv = np.isfinite(v)
            fs = np.isfinite(s)
            if v >= line_s:
                lines += 1
            if s >= step_s:
                up += 1
            if s <= -step_s:
                down += 1
            v_sorted[k] = v if fv else -np.inf
            s_sorted[k] = abs(s) if fs else -np.inf
            if fv:
                low = min(low, v)
                count_v += 1
            add_v = v if fv else 0.0
            sum_v = add_v if k == 0 else sum_v + add_v
            if fs:
                low_s = min(low_s, abs(s))
                pos = pos and s > 0
                neg = neg and s < 0
        score[j] = total
        zmin[j] = low
        zmed[j] = _median(v_sorted)
        n_on = on[j]
        steps = up == n_on or down == n_on
        step_score = low_s if np.isfinite(low_s) else 0.0
        strong = n_on >= 4 and lines == n_on
        backed = n_on >= 4 and lines >= n_on - 1 and zmed[j] >= 2 * line_s
        backed = backed and (dent_z[j] >= dent_s + 2 or broken[j])
        stepped = n_on >= 4 and steps and (dent_z[j] >= dent_s or step_score >= 2 * step_s)
        one_sign = pos or neg
        mean_v = sum_v / max(count_v, 1)
        step_med = _median(s_sorted)
        clear = (y_first - y[j] >= end_left) and (y[j] - y_last >= end_right)
        weak = n_on >= segments - 1 and low >= weak_line_s and mean_v >= line_s
        weak = weak and one_sign and step_med >= weak_step_s and clear
        # a line or a step of the one sign in every stretch
        e_low = np.inf
        e_sum = 0.0
        e_count = 0
        for k in range(rows):
            v = z_v[k, j]
            s = z_s[k, j]
            a = v if np.isfinite(v) else np.nan
            b = (abs(s) if np.isfinite(s) else np.nan) * (1.0 if one_sign else 0.0)
            e = b if np.isnan(a) else (a if np.isnan(b) else max(a, b))
            fe = np.isfinite(e)
            if fe:
                e_low = min(e_low, e)
                e_count += 1
            add_e = e if fe else 0.0
            e_sum = add_e if k == 0 else e_sum + add_e
        e_mean = e_sum / max(e_count, 1)
        both = n_on == segments and e_low >= either_s and e_mean >= either_mean_s and clear
        if width_px:
            both = both and centre[j] >= border_px and centre[j] <= width_px - 1 - border_px
        if strong or backed or stepped or weak or both:
            evidence[j] = score[j] + step_score + 2.0 * dent_z[j]
    return evidence, score, zmin, zmed
