"""The rounding fit of spine edges (:func:`bookbot_bt.perception.rounding.fit_rounding`)
as one kernel: the faces' depth residuals and noise, each end's profile, the arc fit for
every radius of the grid (ends that bend only) and the pick of a radius. The algorithm
and its constants are described in :mod:`bookbot_bt.perception.rounding`; this is its
numpy form's arithmetic, per face end."""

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
def _residuals(points: Any, starts: Any, stops: Any, x0: Any, slope: Any, y_mid: Any) -> Any:
    """Depth residuals of the faces' points to their lines (0 outside faces) and each
    face's depth noise (numpy's bincount sums: in point order)."""
    n_pts = points.shape[0]
    n = starts.shape[0]
    owner = np.full(n_pts, -1, np.int64)
    for i in range(n):
        owner[starts[i] : stops[i]] = i
    resid = np.zeros(n_pts)
    for p in range(n_pts):
        i = owner[p]
        if i >= 0:
            resid[p] = points[p, 0] - (x0[i] + slope[i] * (points[p, 1] - y_mid[i]))
    total = np.zeros(n)
    count = np.zeros(n, np.int64)
    for p in range(1, n_pts):
        i = owner[p]
        if i >= 0 and owner[p - 1] == i:
            total[i] += min(abs(resid[p] - resid[p - 1]), 5e-4)
            count[i] += 1
    noise = np.empty(n)
    for i in range(n):
        noise[i] = max(0.627 * total[i] / max(count[i], 1), 2e-5)
    return resid, noise


@njit(cache=True, nogil=True)
def _smallest_fit(err: Any, noise2: float) -> Any:
    """The radius picked from one row of errors (see rounding's ``_smallest_fit``)."""
    size = err.shape[0]
    least = err[0]
    best = 0
    for k in range(1, size):
        if err[k] < least:
            least, best = err[k], k
    limit = 1.2 * least + 4.0 * noise2
    first, last = -1, size - 1
    for k in range(size):
        if err[k] <= limit:
            if first < 0:
                first = k
            last = k
    first = max(first, 0)
    third = first + (last - first) // 3
    return min(third, max(best, first))


@njit(cache=True, nogil=True)
def rounding_kernel(
    points: Any,
    starts: Any,
    stops: Any,
    x0: Any,
    slope: Any,
    y_mid: Any,
    cos_ends: Any,
    radii: Any,
    end_points: int,
    bend_sigmas: float,
    min_bend_m: float,
    skip_end: int,
) -> Any:
    """Both ends of n faces (points (N, 3) float64 sorted along the stripe; the faces'
    ``starts``/``stops`` (int64) and lines ``x0``, ``slope``, ``y_mid``; per end, left
    ends first, ``cos_ends`` = max(cos(lean), 0.3)) on the radius grid ``radii``: per end
    (2n) the errors and tangents per radius (2n, R; 0 for ends that do not bend), whether
    it bends, its noise and point spacing, and per end the picked radius's index and its
    tangent."""
    n = starts.shape[0]
    n_pts = points.shape[0]
    n_r = radii.shape[0]
    resid, noise_face = _residuals(points, starts, stops, x0, slope, y_mid)
    err = np.zeros((2 * n, n_r))
    s_t = np.zeros((2 * n, n_r))
    bent = np.zeros(2 * n, np.bool_)
    noise = np.empty(2 * n)
    spacing = np.empty(2 * n)
    s = np.zeros(end_points)
    f = np.zeros(end_points)
    valid = np.zeros(end_points, np.bool_)
    buf = np.empty(end_points)
    terms = np.empty(end_points)
    clip_floor = min_bend_m / bend_sigmas
    for e in range(2 * n):
        i = e % n
        left = e < n
        start, stop = starts[i], stops[i]
        m = stop - start
        k_pts = min(end_points, max(m // 2, 1))
        end = start if left else stop - 1
        noise[e] = noise_face[i]
        spacing[e] = abs(points[start, 1] - points[stop - 1, 1]) / max(m - 1, 1)
        y_end = points[end, 1]
        f_max = -np.inf
        for j in range(end_points):
            valid[j] = j < k_pts
            idx = min(max(end + j if left else end - j, 0), n_pts - 1)
            s[j] = abs(y_end - points[idx, 1]) if valid[j] else 0.0
            f[j] = resid[idx] if valid[j] else 0.0
            f_max = max(f_max, f[j])
        tau = max(bend_sigmas * noise[e], min_bend_m)
        bends = 0
        for j in range(min(skip_end + 4, end_points)):
            if valid[j] and f[j] > tau:
                bends += 1
        bent[e] = bends >= 2
        if not bent[e]:
            continue
        for j in range(min(skip_end, end_points)):
            valid[j] = False
        cos = cos_ends[e]
        clip = (3.0 * max(noise[e], clip_floor)) ** 2
        for k in range(n_r):
            r = radii[k]
            counted = 0
            for j in range(end_points):
                if valid[j] and f[j] > tau:
                    reach = np.sqrt(max(2 * r * f[j] - f[j] * f[j], 0.0)) / cos
                    implied = s[j] + reach
                    if not np.isnan(implied):
                        buf[counted] = implied
                        counted += 1
            tangent = 0.0 if counted == 0 else _kth(buf[:counted], (counted - 1) // 2)
            s_t[e, k] = tangent
            for j in range(end_points):
                if valid[j]:
                    a = max(tangent - s[j], 0.0) * cos
                    model = r - np.sqrt(max(r * r - a * a, 0.0)) if a < r else r + (a - r)
                    terms[j] = min((f[j] - model) ** 2, clip)
                else:
                    terms[j] = 0.0
            err[e, k] = _pairwise(terms, 0, end_points) + (1e-6 if f_max > r + tau else 0.0)
    best = np.zeros(2 * n, np.int64)
    tangent_best = np.zeros(2 * n)
    row = np.empty(n_r)
    for i in range(n):
        both = bent[i] and bent[n + i]
        noise2 = max(noise[i], noise[n + i]) ** 2
        for side in range(2):
            e = i + side * n
            for k in range(n_r):
                row[k] = err[i, k] + err[n + i, k] if both else err[e, k]
            best[e] = _smallest_fit(row, noise2)
            tangent_best[e] = s_t[e, best[e]]
    return err, s_t, bent, noise, spacing, best, tangent_best
