"""Each spine edge's rounding, estimated from the stripe's points on its arc.

A spine edge rounded with radius r bends the spine face back: beyond the tangent point,
at lateral distance a (in the book's own cross-section), the surface lies
``f = r - sqrt(r**2 - a**2)`` behind the face's depth line. The stripe follows the arc
until the laser grazes it, so the last points of a face trace part of that circle. In
the laser plane a book leaning by ``lean`` is cut obliquely, which stretches lateral
distances by ``1 / cos(lean)``; depths stay.

:func:`fit_rounding` tries every radius on a grid from 0 to ``MAX_RADIUS_M`` and places
the tangent where the arc's points agree (the median of the tangent each point implies);
the radius with the least squared residual over the end's points wins. The true (unrounded)
edge lies ``r / cos(lean)`` beyond the tangent. When no point bends away by more than the
noise, the stripe ran flat to its end: a sharp edge (r = 0), and the edge lies half a
point spacing beyond the last point. No radius is assumed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face
from bookbot_bt.perception.order_stats import clamp

FloatArray = NDArray[np.float64]

MAX_RADIUS_M = 0.0065
RADII_M = np.linspace(0.0, MAX_RADIUS_M, 27)
#: Points of an end that take part in the fit.
END_POINTS = 16
#: A point bends away when it lies this many noise sigmas behind the face line.
BEND_SIGMAS = 3.0
MIN_BEND_M = 6e-5
_RADII2 = (RADII_M * RADII_M)[None, :, None]
#: The end points left out of the fit: blurred together with what lies beyond the edge.
SKIP_END = 1


@dataclass(frozen=True)
class Rounding:
    """Per face end (n of them): the estimated radius and how far beyond the end point
    the true edge lies, both in m (the offset along y in the laser plane, outward)."""

    radius_m: FloatArray
    offset_m: FloatArray
    bent: NDArray[np.bool_]


def face_residuals(points: FloatArray, faces: list[Face]) -> tuple[FloatArray, FloatArray]:
    """Depth residuals of every face's points to its line (points outside faces: 0), and
    each face's depth noise (from neighbouring points' differences inside it, m)."""
    n = len(faces)
    starts = np.array([f.start for f in faces])
    stops = np.array([f.stop for f in faces])
    owner = np.full(len(points), -1)
    for i in range(n):
        owner[starts[i] : stops[i]] = i
    inside = owner >= 0
    o = np.where(inside, owner, 0)
    x0 = np.array([f.x0_m for f in faces])[o]
    slope = np.array([f.slope for f in faces])[o]
    y_mid = np.array([f.y_mid_m for f in faces])[o]
    resid = np.where(inside, points[:, 0] - (x0 + slope * (points[:, 1] - y_mid)), 0.0)
    step = np.abs(np.diff(resid))
    same = inside[1:] & (owner[1:] == owner[:-1])
    step = np.minimum(step, 5e-4)  # rounded ends and outliers do not set the noise
    total = np.bincount(owner[1:][same], weights=step[same], minlength=n)
    count = np.bincount(owner[1:][same], minlength=n)
    noise = np.maximum(0.627 * total / np.maximum(count, 1), 2e-5)
    return resid, noise


def _end_profiles(
    points: FloatArray,
    faces: list[Face],
    left: NDArray[np.bool_],
    resid: FloatArray,
    noise: FloatArray,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], FloatArray, FloatArray]:
    """Per face end (face i's left end where ``left[i]``, else its right end): distances
    inward from the end (n, K), depth residuals (n, K), validity, the residual noise and
    the typical point spacing."""
    starts = np.array([f.start for f in faces])
    stops = np.array([f.stop for f in faces])
    m = stops - starts
    k = np.minimum(END_POINTS, np.maximum(m // 2, 1))
    j = np.arange(END_POINTS)[None, :]
    valid = j < k[:, None]
    end = np.where(left, starts, stops - 1)
    idx = clamp(end[:, None] + np.where(left[:, None], j, -j), 0, len(points) - 1)
    y = points[:, 1]
    s = np.abs(y[end][:, None] - y[idx])
    f = np.where(valid, resid[idx], 0.0)
    spacing = np.abs(y[starts] - y[stops - 1]) / np.maximum(m - 1, 1)
    return np.where(valid, s, 0.0), f, valid, noise, spacing


def _errors(
    points: FloatArray,
    faces: list[Face],
    lean: FloatArray,
    left: NDArray[np.bool_],
    resid: FloatArray,
    noise_in: FloatArray,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], FloatArray, FloatArray]:
    """Per face end (``left`` as in :func:`_end_profiles`) and radius of the grid: the
    fit's squared error (n, R), the tangent's distance inward from the end point (n, R);
    whether the end bends, its noise, spacing. Only ends that bend are fitted (the others
    are sharp whatever their errors): their rows of the errors and tangents are 0."""
    s, f, valid, noise, spacing = _end_profiles(points, faces, left, resid, noise_in)
    cos = np.maximum(np.cos(lean), 0.3)
    tau = np.maximum(BEND_SIGMAS * noise, MIN_BEND_M)
    bent = (valid & (f > tau[:, None]))[:, : SKIP_END + 4].sum(axis=1) >= 2  # to the end
    valid[:, :SKIP_END] = False  # the last point mixes the edge with what lies beyond
    err = np.zeros((len(f), len(RADII_M)))
    s_t = np.zeros_like(err)
    if bent.all():
        err, s_t = _arc_fit(s, f, valid, cos, noise, tau)
    elif bent.any():
        err[bent], s_t[bent] = _arc_fit(
            s[bent], f[bent], valid[bent], cos[bent], noise[bent], tau[bent]
        )
    return err, s_t, bent, noise, spacing


def _arc_fit(
    s: FloatArray,
    f: FloatArray,
    valid: NDArray[np.bool_],
    cos_lean: FloatArray,
    noise: FloatArray,
    tau: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """The arc fit of each end (its points' inward distances ``s`` and depth residuals
    ``f``) for every radius of the grid: the squared error and the tangent; (n, R) each."""
    arc = valid & (f > tau[:, None])
    cos = cos_lean[:, None, None]
    r = RADII_M[None, :, None]  # (1, R, 1)
    fk = f[:, None, :]
    sk = s[:, None, :]
    # the tangent each bent point implies, per radius: s_t = s + sqrt(2 r f - f^2) / cos
    reach = np.sqrt(np.maximum(2 * r * fk - fk * fk, 0.0)) / cos
    implied = sk + reach
    # only the arc's points count: the others sort last, as inf (so would a NaN, which
    # finite points and leans cannot give)
    if np.isfinite(f).all() and np.isfinite(s).all() and np.isfinite(cos).all():
        taken: NDArray[np.bool_] = arc[:, None, :]
        counted = arc.sum(axis=1)[:, None]  # the same for every radius
    else:
        taken = arc[:, None, :] & ~np.isnan(implied)
        counted = taken.sum(axis=2)
    none = counted == 0
    count = np.broadcast_to(np.maximum(counted, 1), implied.shape[:2])
    # the median of the counted values: sort with inf last and pick the middle one
    ordered = np.sort(np.where(taken, implied, np.inf), axis=2)
    size = ordered.shape[2]
    middle = np.arange(ordered.shape[0] * ordered.shape[1]).reshape(count.shape) * size
    mid = np.take(ordered, middle + (count - 1) // 2)
    s_t = np.where(none, 0.0, mid)
    a = np.maximum(s_t[:, :, None] - sk, 0.0) * cos
    model = np.where(a < r, r - np.sqrt(np.maximum(_RADII2 - a * a, 0.0)), r + (a - r))
    clip = (3.0 * np.maximum(noise, MIN_BEND_M / BEND_SIGMAS))[:, None, None] ** 2
    err = np.where(valid[:, None, :], np.minimum((fk - model) ** 2, clip), 0.0).sum(axis=2)
    err = err + np.where(f.max(axis=1)[:, None] > RADII_M[None, :] + tau[:, None], 1e-6, 0.0)
    return err, s_t


def _smallest_fit(err: FloatArray, noise2: FloatArray) -> NDArray[np.intp]:
    """Per row, a radius among those whose error is within the noise of the least one (a
    short arc fits many): the best fitting, but no larger than a third into that range
    (chosen on shelves of three renderers: larger radii overshoot the edge)."""
    good = err <= 1.2 * err.min(axis=1, keepdims=True) + 4.0 * noise2
    first = np.argmax(good, axis=1)
    last = good.shape[1] - 1 - np.argmax(good[:, ::-1], axis=1)
    best = np.argmin(err, axis=1)
    third = first + (last - first) // 3
    out: NDArray[np.intp] = np.minimum(third, np.maximum(best, first))
    return out


def fit_rounding(
    points: FloatArray, faces: list[Face], lean: FloatArray
) -> tuple[Rounding, Rounding]:
    """The rounding of the faces' left and right ends, given their leans.

    A book's two spine edges share one binding, so when both ends bend, one radius is
    fitted to both (each end with its own tangent); an end that does not bend is sharp.
    """
    n = len(faces)
    if n == 0:
        z = np.zeros(0)
        empty = Rounding(z, z.copy(), np.zeros(0, bool))
        return empty, empty
    cos = np.maximum(np.cos(lean), 0.3)
    resid, noise = face_residuals(points, faces)
    # both ends of every face in one batch: each row is independent of the others
    ends_left = np.concatenate([np.ones(n, bool), np.zeros(n, bool)])
    lean2 = np.concatenate([lean, lean])
    err, st, bent, noise_end, sp = _errors(
        points, faces + faces, lean2, ends_left, resid, np.concatenate([noise, noise])
    )
    err_l, st_l, bent_l, n_l, sp_l = err[:n], st[:n], bent[:n], noise_end[:n], sp[:n]
    err_r, st_r, bent_r, n_r, sp_r = err[n:], st[n:], bent[n:], noise_end[n:], sp[n:]
    both = (bent_l & bent_r)[:, None]
    noise2 = (np.maximum(n_l, n_r) ** 2)[:, None]
    best_l = _smallest_fit(np.where(both, err_l + err_r, err_l), noise2)
    best_r = _smallest_fit(np.where(both, err_l + err_r, err_r), noise2)
    out = []
    for best, s_t, bent, spacing in ((best_l, st_l, bent_l, sp_l), (best_r, st_r, bent_r, sp_r)):
        radius = RADII_M[best]
        offset = radius / cos - s_t[np.arange(n), best]
        out.append(
            Rounding(
                np.where(bent, radius, 0.0),
                np.where(bent, np.maximum(offset, 0.0), 0.5 * spacing),
                bent,
            )
        )
    return out[0], out[1]
