"""The pipeline's faster forms give the same values, bit for bit, as the direct forms
they replace (kept here as references): the edge-line fit, the stripe's track, the
matched filter, the clipped stripes' centres, the edges' rounding and the seams' evidence.

Inputs are rendered shelves of every variation factor (seeds no benchmark uses) and
anchors both inside the image and at or past its border, where the fast forms fall back
to clamping.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import (
    CORNER_FLAT_SLOPE,
    CORNER_TURN,
    DEPTH_STEP_M,
    GROOVE_DEPTH_M,
    NOISE_POINTS,
    NOISE_SIGMAS,
    SAME_SURFACE_M,
    Face,
    split_surfaces,
)
from bookbot_bt.perception.edge_lines import COARSE_ANGLES, COARSE_OFFSETS, FINE_ROWS
from bookbot_bt.perception.evaluate import varied_frames
from bookbot_bt.perception.ghosts import (
    MAX_RUN,
    MIN_SIGNAL,
    SMOOTH_COLS,
    WIDER_ROWS,
    brighter_clipped,
    run_widths,
)
from bookbot_bt.perception.inclination import (
    SIGN_HALF_COLS,
    SIGN_HALF_ROWS,
    SIGN_MIN_CONTRAST,
    SIGN_SKIP_ROWS,
    edge_signs,
    fit_edge_slopes,
)
from bookbot_bt.perception.locate import analyse
from bookbot_bt.perception.matched import (
    FAINT_BRIDGE,
    FAINT_LOW,
    FAINT_SNR,
    FLANK_ROWS,
    LOCAL_COLS,
    LOCAL_SHARE,
    MATCH_WIDTHS,
    MIN_FAINT_RUN,
    OWN_SHARE,
    OWN_SNR,
    difference,
    faint_columns,
    faint_runs,
    matched_response,
    prominence,
    response_noise,
    stripe_snr,
)
from bookbot_bt.perception.render import FACTORS
from bookbot_bt.perception.rounding import (
    BEND_SIGMAS,
    END_POINTS,
    MIN_BEND_M,
    RADII_M,
    SKIP_END,
    fit_ends,
    fit_rounding,
)
from bookbot_bt.perception.saturated import (
    FULL_SCALE,
    SAT_REACH,
    SAT_RUN,
    leading,
    saturated_centres,
)
from bookbot_bt.perception.seams import (
    DENT_SIGMAS,
    EITHER_BORDER_PX,
    EITHER_MEAN_SIGMAS,
    EITHER_SIGMAS,
    LINE_SIGMAS,
    MIN_SPACING_M,
    OFFSETS,
    SEGMENTS,
    SHIFT_PX,
    STEP_FLOOR,
    STEP_SIGMAS,
    VALLEY_FLOOR,
    WEAK_END_M,
    WEAK_LINE_SIGMAS,
    WEAK_STEP_SIGMAS,
    WIDTH_PX,
    _decide,
    face_evidence,
)
from bookbot_bt.perception.stripe import (
    BURNT_LEVEL,
    HALF_WINDOW,
    MIN_DIFF,
    MIN_RATIO,
    PLATEAU_ROWS,
    PLATEAU_SHARE,
    TRACK_COLS,
    TRACK_ROWS,
    TRACK_SHARE,
    _strongest_track,
)

FloatArray = NDArray[np.float64]
SEEDS = [[77, 3, 0], [77, 3, 1], [77, 3, 2]]


@pytest.fixture(scope="module")
def frames(sensor: SensorModel) -> list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]:
    out = []
    for i, seed in enumerate(SEEDS):
        laser, plain, _, _ = varied_frames(seed, tuple(FACTORS) if i else (), sensor)
        out.append((laser, plain))
    return out


# ------------------------------------------------------------------ reference forms
def _ref_gather(grad: NDArray[np.float32], rows: Any, cols: Any) -> Any:
    h, w = grad.shape
    r = np.rint(rows).astype(np.intp)
    c = np.rint(cols).astype(np.intp)
    inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
    flat = np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)
    return np.where(inside, grad.ravel()[flat], np.float32(0.0))


def _ref_gather_int(grad: NDArray[np.float32], r: Any, c: Any) -> Any:
    h, w = grad.shape
    return grad.ravel()[np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)]


def reference_fit(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
) -> tuple[FloatArray, FloatArray, Any, FloatArray]:
    """The edge-line fit in its direct form (the code before the fast form)."""
    n = len(cols)
    coarse_rows = FINE_ROWS[::3]
    tan = np.tan(COARSE_ANGLES)
    table = np.rint(
        COARSE_OFFSETS[None, :, None] + tan[:, None, None] * coarse_rows[None, None, :]
    ).astype(np.int32)
    c = np.rint(cols).astype(np.int32)[:, None, None, None] + table[None]
    r = np.rint(rows).astype(np.int32)[:, None, None, None] + coarse_rows.astype(np.int32)
    g = _ref_gather_int(grad, r, c) * signs[:, None, None, None].astype(np.float32)
    score = np.maximum(g, 0.0).sum(axis=3).reshape(n, -1)
    best = np.argmax(score, axis=1)
    slope = tan[best // len(COARSE_OFFSETS)]
    col0 = cols + COARSE_OFFSETS[best % len(COARSE_OFFSETS)]
    fine_rows = FINE_ROWS
    inliers: Any = np.zeros(n, np.int64)
    rms = np.full(n, np.inf)
    for half_window in (3, 2):
        window = np.arange(-half_window, half_window + 1, dtype=np.float64)
        centre = col0[:, None] + slope[:, None] * fine_rows[None, :]
        cc = np.rint(centre)[:, :, None] + window[None, None, :]
        rr = np.broadcast_to((rows[:, None] + fine_rows[None, :])[:, :, None], cc.shape)
        g = _ref_gather(grad, rr, cc) * signs[:, None, None]
        k = np.clip(np.argmax(g, axis=2), 1, len(window) - 2)
        e, j = np.meshgrid(np.arange(n), np.arange(len(fine_rows)), indexing="ij")
        left, mid, right = g[e, j, k - 1], g[e, j, k], g[e, j, k + 1]
        denom = left - 2 * mid + right
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = np.where(denom < -1e-9, 0.5 * (left - right) / denom, 0.0)
        edge_col = cc[e, j, k] + np.clip(shift, -0.5, 0.5)
        peak = mid
        strong = peak > 0.3 * np.maximum(np.median(np.maximum(peak, 0), axis=1, keepdims=True), 1)
        use = strong & (peak > 8.0)
        for _ in range(2):
            w = use.astype(np.float64)
            sw = np.maximum(w.sum(axis=1), 1e-9)
            rm = (w * fine_rows).sum(axis=1) / sw
            cm = (w * edge_col).sum(axis=1) / sw
            dr = fine_rows[None, :] - rm[:, None]
            sxx = (w * dr * dr).sum(axis=1)
            sxy = (w * dr * (edge_col - cm[:, None])).sum(axis=1)
            ok = (w.sum(axis=1) >= 6) & (sxx > 1e-9)
            new_slope = np.where(ok, sxy / np.maximum(sxx, 1e-9), slope)
            new_col0 = np.where(ok, cm - new_slope * rm, col0)
            resid = edge_col - (new_col0[:, None] + new_slope[:, None] * fine_rows[None, :])
            use = use & (np.abs(resid) < 1.0)
        slope, col0 = new_slope, new_col0
        inliers = use.sum(axis=1)
        rms = np.sqrt(np.where(use, resid**2, 0.0).sum(axis=1) / np.maximum(inliers, 1))
    return slope, col0, inliers, rms


def reference_track(signal: NDArray[Any]) -> NDArray[np.intp]:
    """The stripe's track on the frame as it is (not transposed)."""
    height, width = signal.shape
    cols = np.arange(width)
    summed = cv2.boxFilter(signal, cv2.CV_32F, (1, 5), normalize=False)
    own = np.argmax(summed, axis=0)
    wide = cv2.boxFilter(signal, cv2.CV_16U, (TRACK_COLS, 5), normalize=False)
    centre = np.argmax(wide, axis=0)
    reach = np.arange(-TRACK_ROWS, TRACK_ROWS + 1)
    near = np.clip(centre[None, :] + reach[:, None], 0, height - 1)
    local = near[np.argmax(summed[near, cols[None, :]], axis=0), cols]
    keep = summed[local, cols] >= TRACK_SHARE * summed[own, cols]
    out: NDArray[np.intp] = np.where(keep, local, own)
    return out


def row_median(values: FloatArray) -> FloatArray:
    """Per row, the median of the finite values (NaN where none)."""
    finite = np.isfinite(values)
    count = finite.sum(axis=1)
    ordered = np.sort(np.where(finite, values, np.inf), axis=1)
    lo = np.take_along_axis(ordered, np.maximum((count - 1) // 2, 0)[:, None], axis=1)[:, 0]
    hi = np.take_along_axis(ordered, np.maximum(count // 2, 0)[:, None], axis=1)[:, 0]
    out: FloatArray = np.where(count > 0, 0.5 * (lo + hi), np.nan)
    return out


# ------------------------------------------------------------------ the comparisons
def _anchors(rng: np.random.Generator, width: int, height: int) -> tuple[FloatArray, FloatArray]:
    """Anchors anywhere on the image, at its border and past it."""
    cols = np.concatenate(
        [rng.uniform(60, width - 60, 20), [0.3, 5.0, 30.0, width - 20.2, width - 1.0, -6.0]]
    )
    rows = np.concatenate(
        [rng.uniform(60, height - 60, 20), [200.0, 10.4, 230.0, 436.0, 100.0, 220.0]]
    )
    return cols, rows


def test_the_edge_line_fit_equals_its_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(5)
    for laser, plain in frames:
        for image in (plain, laser):
            rect = sensor.undistort(image)
            grad = np.asarray(cv2.Sobel(rect, cv2.CV_32F, 1, 0, ksize=3), np.float32)
            cols, rows = _anchors(rng, sensor.width, sensor.height)
            signs = np.where(rng.random(len(cols)) < 0.5, 1.0, -1.0)
            fast = fit_edge_slopes(grad, cols, rows, signs)
            ref = reference_fit(grad, cols, rows, signs)
            for got, want in zip(
                (fast.slope, fast.col0, fast.inliers, fast.rms_px), ref, strict=True
            ):
                assert np.array_equal(got, want, equal_nan=True)
            # all anchors inside (the unclamped path alone) and a single edge
            inner = slice(0, 20)
            fast = fit_edge_slopes(grad, cols[inner], rows[inner], signs[inner])
            assert np.array_equal(
                fast.slope, reference_fit(grad, cols[inner], rows[inner], signs[inner])[0]
            )
            one = fit_edge_slopes(grad, cols[-1:], rows[-1:], signs[-1:])
            assert np.array_equal(
                one.col0, reference_fit(grad, cols[-1:], rows[-1:], signs[-1:])[1]
            )


def test_the_stripe_track_equals_its_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    for laser, plain in frames:
        for signal in (cv2.subtract(laser, plain), laser):
            signal_t = cv2.transpose(signal)
            summed_t = cv2.boxFilter(signal_t, cv2.CV_32F, (5, 1), normalize=False)
            cols = np.arange(signal.shape[1])
            assert np.array_equal(
                _strongest_track(signal_t, summed_t, cols), reference_track(signal)
            )


def reference_snr(
    laser: NDArray[np.uint8],
    plain: NDArray[np.uint8],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    band: tuple[int, int],
) -> FloatArray:
    """The matched filter's prominence over its noise with both boxes over the band."""
    height = laser.shape[0]
    lo, hi = max(band[0], 0), min(band[1], height)
    inside = (rows >= lo + FLANK_ROWS) & (rows < hi - FLANK_ROWS)
    diff = difference(laser[lo:hi], plain[lo:hi])
    rows = np.clip(rows - lo, 0, hi - lo - 1)
    best = np.zeros(len(cols))
    for width in MATCH_WIDTHS:
        own, wide = matched_response(diff, width)
        own_prom = prominence(own, rows, cols)
        wide_prom = prominence(wide, rows, cols)
        snr = wide_prom / response_noise(wide)[cols]
        alone = own_prom >= OWN_SNR * response_noise(own)[cols]
        alone &= own_prom >= OWN_SHARE * wide_prom
        best = np.maximum(best, np.where(alone & inside, snr, 0.0))
    return best


def reference_saturated(
    laser: NDArray[np.uint8], rows: FloatArray, cols: NDArray[np.intp]
) -> FloatArray:
    """The clipped stripes' centres, one seed shift at a time."""
    height = laser.shape[0]
    start = np.clip(np.rint(rows).astype(np.intp), 0, height - 1)
    reach = np.arange(SAT_REACH + 1)
    sat = laser >= FULL_SCALE
    out = np.full(len(cols), np.nan)
    any_sat = np.asarray(sat.any(axis=0), bool)[cols]
    for shift in (0, -1, 1, -2, 2):
        seed = np.clip(start + shift, 0, height - 1)
        todo = np.isnan(out) & any_sat & sat[seed, cols]
        if not todo.any():
            continue
        s, c = seed[todo], cols[todo]
        up_rows = np.clip(s[None, :] - reach[:, None], 0, height - 1)
        down_rows = np.clip(s[None, :] + reach[:, None], 0, height - 1)
        up = np.cumprod(sat[up_rows, c[None, :]], axis=0).sum(axis=0) - 1
        down = np.cumprod(sat[down_rows, c[None, :]], axis=0).sum(axis=0) - 1
        first, last = s - up, s + down
        above = laser[np.clip(first - 1, 0, height - 1), c].astype(np.float64)
        below = laser[np.clip(last + 1, 0, height - 1), c].astype(np.float64)
        floor = np.minimum(above, below)
        span = np.maximum(FULL_SCALE - floor, 1.0)
        top = first - np.clip((above - floor) / span, 0.0, 1.0)
        bottom = last + np.clip((below - floor) / span, 0.0, 1.0)
        centre = np.where(last - first + 1 >= SAT_RUN, 0.5 * (top + bottom), np.nan)
        out[np.nonzero(todo)[0]] = centre
    return out


def test_the_matched_filter_equals_its_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    rng = np.random.default_rng(8)
    for laser, plain in frames:
        height, width = laser.shape
        cols = np.arange(width)
        rows = np.argmax(cv2.subtract(laser, plain), axis=0).astype(np.intp)
        rows[::7] = rng.integers(0, height, len(rows[::7]))  # rows anywhere, and near the ends
        for band in ((int(rows.min()) - 40, int(rows.max()) + 41), (0, height), (150, 260)):
            got = stripe_snr(laser, plain, rows, cols, band)
            assert np.array_equal(got, reference_snr(laser, plain, rows, cols, band))
        for w in (333, 501):  # other widths: OpenCV's row loops end elsewhere
            narrow_l, narrow_p = (
                np.ascontiguousarray(laser[:, :w]),
                np.ascontiguousarray(plain[:, :w]),
            )
            band = (int(rows.min()) - 40, int(rows.max()) + 41)
            assert np.array_equal(
                stripe_snr(narrow_l, narrow_p, rows[:w], cols[:w], band),
                reference_snr(narrow_l, narrow_p, rows[:w], cols[:w], band),
            )
        some = cols[::3]  # a subset of the columns
        assert np.array_equal(
            stripe_snr(laser, plain, rows[some], some, (100, 300)),
            reference_snr(laser, plain, rows[some], some, (100, 300)),
        )


def test_the_clipped_stripes_centres_equal_their_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    rng = np.random.default_rng(9)
    for laser, _ in frames:
        width = laser.shape[1]
        cols = np.arange(width)
        # a clipped band on part of the columns, estimates a few rows off
        clipped = laser.copy()
        clipped[200:207, 100:300] = 255
        clipped[210:212, 250:400] = 255
        for image in (laser, clipped):
            rows = np.argmax(image, axis=0) + rng.uniform(-2.6, 2.6, width)
            got = saturated_centres(image, rows, cols)
            assert np.array_equal(got, reference_saturated(image, rows, cols), equal_nan=True)
            assert np.array_equal(
                saturated_centres(image, rows[50:90], cols[50:90]),
                reference_saturated(image, rows[50:90], cols[50:90]),
                equal_nan=True,
            )


def reference_faint(snr: FloatArray, contrast: FloatArray, strong: Any) -> Any:
    """The faint columns, one run at a time."""

    def runs(mask: Any) -> list[Any]:
        idx = np.nonzero(mask)[0]
        if len(idx) == 0:
            return []
        return list(np.split(idx, np.nonzero(np.diff(idx) > FAINT_BRIDGE + 1)[0] + 1))

    candidate = ~strong
    out = np.zeros(len(candidate), bool)
    for run in runs(candidate & (snr >= FAINT_LOW)):
        if len(run) >= MIN_FAINT_RUN and float(np.median(snr[run])) >= FAINT_SNR:
            out[run] = True
    low = candidate & (snr >= FAINT_LOW)
    ref = np.where(strong, contrast, np.nan)
    windows = np.lib.stride_tricks.sliding_window_view(
        np.pad(ref, LOCAL_COLS, constant_values=np.nan), 2 * LOCAL_COLS + 1
    )
    local = np.full(len(ref), np.inf)
    ask = np.nonzero(low)[0]
    if len(ask):
        near = windows[ask]
        local[ask] = np.where(np.isfinite(near).any(axis=1), row_median(near), np.inf)
    similar = low & (contrast >= LOCAL_SHARE * local)
    for run in runs(strong | similar):
        if len(run) >= MIN_FAINT_RUN:
            out[run] |= similar[run]
    return out


def test_the_faint_columns_equal_their_direct_form() -> None:
    rng = np.random.default_rng(10)
    for trial in range(40):
        n = 512
        # runs of faint and strong columns of random lengths, gaps, prominences
        snr = np.repeat(rng.uniform(0.0, 12.0, 64), 8)[:n] + rng.normal(0, 1.5, n)
        strong = np.repeat(rng.random(64) < 0.4, 8)[:n] & (rng.random(n) < 0.95)
        contrast = rng.uniform(5.0, 80.0, n)
        if trial % 4 == 0:
            snr = np.round(snr)  # ties in the runs' medians
        got = faint_columns(snr, contrast, strong)
        assert np.array_equal(got, reference_faint(snr, contrast, strong))
        # the runs alone: no strong columns to join
        none = np.zeros(n, bool)
        assert np.array_equal(faint_runs(snr, ~none), reference_faint(snr, contrast, none))
        assert np.array_equal(faint_columns(snr, contrast, none), faint_runs(snr, ~none))


def reference_residuals(points: FloatArray, faces: list[Face]) -> tuple[FloatArray, FloatArray]:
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


def reference_profiles(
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
    idx = np.clip(end[:, None] + np.where(left[:, None], j, -j), 0, len(points) - 1)
    y = points[:, 1]
    s = np.abs(y[end][:, None] - y[idx])
    f = np.where(valid, resid[idx], 0.0)
    spacing = np.abs(y[starts] - y[stops - 1]) / np.maximum(m - 1, 1)
    return np.where(valid, s, 0.0), f, valid, noise, spacing


def reference_smallest_fit(err: FloatArray, noise2: FloatArray) -> NDArray[np.intp]:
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


def reference_errors(
    points: FloatArray, faces: list[Face], lean: FloatArray, left: Any, resid: Any, noise_in: Any
) -> tuple[Any, ...]:
    """The rounding fit's errors per radius, its medians through NaN and take_along_axis."""
    s, f, valid, noise, spacing = reference_profiles(points, faces, left, resid, noise_in)
    cos = np.maximum(np.cos(lean), 0.3)[:, None, None]
    tau = np.maximum(BEND_SIGMAS * noise, MIN_BEND_M)
    bent = (valid & (f > tau[:, None]))[:, : SKIP_END + 4].sum(axis=1) >= 2
    valid[:, :SKIP_END] = False
    arc = valid & (f > tau[:, None])
    r = RADII_M[None, :, None]
    fk, sk = f[:, None, :], s[:, None, :]
    reach = np.sqrt(np.maximum(2 * r * fk - fk * fk, 0.0)) / cos
    implied = np.where(arc[:, None, :], sk + reach, np.nan)
    none = np.isnan(implied).all(axis=2)
    count = np.maximum((~np.isnan(implied)).sum(axis=2), 1)
    ordered = np.sort(np.where(np.isnan(implied), np.inf, implied), axis=2)
    mid = np.take_along_axis(ordered, ((count - 1) // 2)[:, :, None], axis=2)[:, :, 0]
    s_t = np.where(none, 0.0, mid)
    a = np.maximum(s_t[:, :, None] - sk, 0.0) * cos
    model = np.where(a < r, r - np.sqrt(np.maximum(r * r - a * a, 0.0)), r + (a - r))
    clip = (3.0 * np.maximum(noise, MIN_BEND_M / BEND_SIGMAS))[:, None, None] ** 2
    err = np.where(valid[:, None, :], np.minimum((fk - model) ** 2, clip), 0.0).sum(axis=2)
    err = err + np.where(f.max(axis=1)[:, None] > RADII_M[None, :] + tau[:, None], 1e-6, 0.0)
    return err, s_t, bent, noise, spacing


def reference_rounding(points: FloatArray, faces: list[Face], lean: FloatArray) -> Any:
    """The rounding of both ends of every face, every end fitted."""
    n = len(faces)
    cos = np.maximum(np.cos(lean), 0.3)
    resid, noise = reference_residuals(points, faces)
    left = np.concatenate([np.ones(n, bool), np.zeros(n, bool)])
    err, st, bent, noise_end, sp = reference_errors(
        points,
        faces + faces,
        np.concatenate([lean, lean]),
        left,
        resid,
        np.concatenate([noise, noise]),
    )
    both = (bent[:n] & bent[n:])[:, None]
    noise2 = (np.maximum(noise_end[:n], noise_end[n:]) ** 2)[:, None]
    out = []
    for side in (slice(0, n), slice(n, 2 * n)):
        best = reference_smallest_fit(np.where(both, err[:n] + err[n:], err[side]), noise2)
        radius = RADII_M[best]
        offset = radius / cos - st[side][np.arange(n), best]
        out.append(
            (
                np.where(bent[side], radius, 0.0),
                np.where(bent[side], np.maximum(offset, 0.0), 0.5 * sp[side]),
                bent[side],
            )
        )
    return out


def test_the_rounding_fit_equals_its_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(11)
    checked = 0
    for laser, plain in frames:
        result = analyse(laser, sensor, plain)
        faces = list(result.faces)
        if not faces:
            continue
        points = result.points
        resid, noise = reference_residuals(points, faces)
        n = len(faces)
        lean = rng.uniform(-0.5, 0.5, n)
        left = np.concatenate([np.ones(n, bool), np.zeros(n, bool)])
        noise2 = np.concatenate([noise, noise])
        err, s_t, bent, noise_end, spacing, _, _ = fit_ends(points, faces, lean)
        want = reference_errors(
            points, faces + faces, np.concatenate([lean, lean]), left, resid, noise2
        )
        # the ends that bend are fitted as before; the others are sharp whatever their fit
        assert np.array_equal(err[bent], want[0][bent])
        assert np.array_equal(s_t[bent], want[1][bent])
        for got_part, want_part in zip((bent, noise_end, spacing), want[2:], strict=True):
            assert np.array_equal(got_part, want_part)
        for got_end, want_end in zip(
            fit_rounding(points, faces, lean),
            reference_rounding(points, faces, lean),
            strict=True,
        ):
            assert np.array_equal(got_end.radius_m, want_end[0])
            assert np.array_equal(got_end.offset_m, want_end[1])
            assert np.array_equal(got_end.bent, want_end[2])
        checked += int(bent.sum())
    assert checked >= 5
    assert END_POINTS >= SKIP_END + 4  # the bend test reads the end's first five points


# ------------------------------------------------------------------ the seams' evidence
def _ref_samples(
    rect: NDArray[np.float32], row0: int, cols: FloatArray, rows: FloatArray, slopes: FloatArray
) -> Any:
    """The grey levels along the lines sampled (the maps built by numpy)."""
    offsets = OFFSETS.astype(np.float32)
    mapx = (cols[None, :] + slopes[None, :] * offsets[:, None]).astype(np.float32)
    mapy = (rows[None, :] + offsets[:, None] - row0).astype(np.float32)
    return cv2.remap(
        rect, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0
    )


def _ref_profiles(values: NDArray[np.float32]) -> FloatArray:
    """The stretches' mean grey levels of the remapped lines (NaN off the image)."""
    values = np.where(values < 0, np.nan, values)
    groups = np.array_split(np.arange(values.shape[0]), SEGMENTS)
    out = np.full((SEGMENTS, values.shape[1]), np.nan)
    for k, g in enumerate(groups):
        part = values[g]
        count = np.isfinite(part).sum(axis=0)
        total = np.nansum(part, axis=0)
        out[k] = np.where(count >= len(g) // 2, total / np.maximum(count, 1), np.nan)
    return out


def _ref_robust_sigma(values: FloatArray, floor: float) -> FloatArray:
    mad = row_median(np.abs(values - row_median(values)[:, None]))
    out: FloatArray = np.maximum(1.4826 * np.nan_to_num(mad, nan=floor), floor)
    return out


def _ref_stacked(blocks: list[FloatArray]) -> FloatArray:
    width = max(b.shape[1] for b in blocks)
    out = np.full((sum(b.shape[0] for b in blocks), width), np.nan)
    row = 0
    for b in blocks:
        out[row : row + b.shape[0], : b.shape[1]] = b
        row += b.shape[0]
    return out


def _ref_shift_max(z: FloatArray, reach: int) -> FloatArray:
    out = z.copy()
    finite = np.where(np.isfinite(z), z, -np.inf)
    for k in range(1, reach + 1):
        out[:, k:] = np.fmax(out[:, k:], finite[:, :-k])
        out[:, :-k] = np.fmax(out[:, :-k], finite[:, k:])
    return np.where(np.isfinite(z), out, np.nan)


def _ref_dents(points: FloatArray, face: Face, y_seam: FloatArray) -> tuple[FloatArray, Any]:
    y = points[face.start : face.stop, 1]
    resid = points[face.start : face.stop, 0] - (face.x0_m + face.slope * (y - face.y_mid_m))
    sigma = max(1.4826 * float(np.median(np.abs(resid - np.median(resid)))), 2e-5)
    dz = np.zeros(len(y_seam))
    gap = np.zeros(len(y_seam), bool)
    for k, ys in enumerate(y_seam):
        d = np.abs(y - ys)
        near = d < 0.0012
        ring = (d > 0.002) & (d < 0.005)
        if not near.any():
            gap[k] = True
            continue
        base = float(np.median(resid[ring])) if ring.any() else 0.0
        dz[k] = (float(resid[near].max()) - base) / sigma
        gap[k] = not (d < 0.0008).any()
    return dz, gap


def reference_evidence(
    rect: NDArray[np.float32],
    row0: int,
    points: FloatArray,
    pixels: FloatArray,
    faces: list[Face],
    slopes: FloatArray,
    fx: float,
) -> list[tuple[Any, ...]]:
    """The seams' evidence per face in its direct form: (face, centre, y, z_v, z_raw,
    z_s, on, dent_z, broken)."""
    todo = []
    for i, face in enumerate(faces):
        pc = pixels[face.start : face.stop, 0]
        pr = pixels[face.start : face.stop, 1]
        py = points[face.start : face.stop, 1]
        if len(pc) < 8:
            continue
        order = np.argsort(pc)
        pc, pr, py = pc[order], pr[order], py[order]
        depth = float(np.median(points[face.start : face.stop, 0]))
        margin_px = MIN_SPACING_M * fx / depth
        c0, c1 = pc[0] + margin_px, pc[-1] - margin_px
        if c1 - c0 < 1:
            continue
        cols = np.arange(
            int(np.floor(c0)) - WIDTH_PX, int(np.ceil(c1)) + WIDTH_PX + 1, dtype=np.float64
        )
        todo.append((i, pc, pr, py, cols))
    if not todo:
        return []
    all_cols = np.concatenate([t[4] for t in todo])
    all_rows = np.concatenate([np.interp(t[4], t[1], t[2]) for t in todo])
    all_slopes = np.concatenate([np.full(len(t[4]), float(slopes[t[0]])) for t in todo])
    profiles = _ref_profiles(_ref_samples(rect, row0, all_cols, all_rows, all_slopes))
    bounds = np.cumsum([0] + [len(t[4]) for t in todo])
    w = WIDTH_PX
    profs = [profiles[:, a:b] for a, b in itertools.pairwise(bounds)]
    valleys = [0.5 * (p[:, : -2 * w] + p[:, 2 * w :]) - p[:, w:-w] for p in profs]
    steps_all = [p[:, 2 * w :] - p[:, : -2 * w] for p in profs]
    sigma_v = _ref_robust_sigma(_ref_stacked(valleys), VALLEY_FLOOR).reshape(len(todo), -1)
    sigma_s = _ref_robust_sigma(_ref_stacked(steps_all), STEP_FLOOR).reshape(len(todo), -1)
    out = []
    for t, ((i, pc, _, py, cols), prof) in enumerate(zip(todo, profs, strict=True)):
        centre = cols[w:-w]
        z_raw = valleys[t] / sigma_v[t][:, None]
        z_v = _ref_shift_max(z_raw, SHIFT_PX)
        z_s = steps_all[t] / sigma_s[t][:, None]
        on = np.isfinite(prof[:, w:-w]).sum(axis=0)
        y_c = np.interp(centre, pc, py)
        lines = (z_v >= LINE_SIGMAS).sum(axis=0)
        steps = ((z_s >= STEP_SIGMAS).sum(axis=0) == on) | ((z_s <= -STEP_SIGMAS).sum(axis=0) == on)
        dent_z = np.zeros(len(centre))
        broken = np.zeros(len(centre), bool)
        maybe = np.nonzero((on >= 4) & ((lines >= on - 1) | steps))[0]
        if len(maybe):
            dent_z[maybe], broken[maybe] = _ref_dents(points, faces[i], y_c[maybe])
        out.append((i, centre, y_c, z_v, z_raw, z_s, on, dent_z, broken))
    return out


def test_the_seams_evidence_equals_its_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(12)
    asked = 0
    for laser, plain in frames:
        result = analyse(laser, sensor, plain)
        faces = list(result.faces)
        assert faces
        rect = sensor.undistort(plain).astype(np.float32)
        rect[~sensor.rectified_valid()] = np.nan
        slopes = rng.uniform(-0.4, 0.4, len(faces))
        slopes[::2] = 0.0
        for face, slope in zip(faces, slopes, strict=True):
            # a seam's dark line down the middle of every face, at the face's slope
            col, row = result.pixels[(face.start + face.stop) // 2]
            for r in range(sensor.height):
                c = round(col + slope * (r - row))
                if 0 <= c < sensor.width:
                    rect[r, c] *= np.float32(0.5)
        # the whole frame, and a band cut close to the stripe (lines run off it)
        rows = result.pixels[:, 1]
        row0 = max(int(rows.min()) - 30, 0)
        for band, start in ((rect, 0), (rect[row0 : int(rows.max()) + 60], row0)):
            args = (band, start, result.points, result.pixels, faces, slopes, sensor.fx)
            got = face_evidence(*args)
            want = reference_evidence(*args)
            assert len(got) == len(want) > 0
            for ev, ref in zip(got, want, strict=True):
                assert ev.face == ref[0]
                fields = (ev.centre, ev.y, ev.z_v, ev.z_raw, ev.z_s, ev.on, ev.dent_z, ev.broken)
                for a, b in zip(fields, ref[1:], strict=True):
                    assert np.array_equal(a, b, equal_nan=True)
                asked += int(np.count_nonzero(ref[7])) + int(np.count_nonzero(ref[8]))
    assert asked >= 5  # the stripe's dents were measured somewhere


# ------------------------------------------------------------------ the stripe's windows
def reference_window(
    laser: NDArray[np.uint8],
    plain: NDArray[np.uint8] | None,
    summed_t: NDArray[np.float32],
    peak_rows: NDArray[np.intp],
    threshold: int,
) -> tuple[Any, ...]:
    """The plateau's middle and the centre window's levels (rows, lo, peak, found,
    contrast, burnt, window signal) in their numpy form."""
    signal = cv2.subtract(laser, plain) if plain is not None else laser
    height, width = laser.shape
    cols = np.arange(width)
    reach = np.arange(-PLATEAU_ROWS, PLATEAU_ROWS + 1)
    near_rows = np.clip(peak_rows[None, :] + reach[:, None], 0, height - 1)
    top = summed_t[cols, peak_rows]
    near = np.take(summed_t, cols[None, :] * height + near_rows)
    flat = near >= PLATEAU_SHARE * top[None, :]
    up = leading(flat[PLATEAU_ROWS::-1]) - 1
    down = leading(flat[PLATEAU_ROWS:]) - 1
    peak_rows = np.clip(peak_rows + (down - up) // 2, 0, height - 1)
    lo = np.clip(peak_rows - HALF_WINDOW, 0, height - 2 * HALF_WINDOW - 1)
    offsets = np.arange(2 * HALF_WINDOW + 1)
    at = (lo[None, :] + offsets[:, None]) * width + cols[None, :]
    laser_win = np.take(laser, at)
    peak = laser_win.max(axis=0).astype(np.float64)
    found = peak >= threshold
    if plain is not None:
        diff = np.take(signal, at).astype(np.float64)
        plain_win = np.take(plain, at)
        ratio = diff / np.maximum(plain_win.astype(np.float64), 8.0)
        found |= (diff.max(axis=0) >= MIN_DIFF) & (ratio.max(axis=0) >= MIN_RATIO)
        win_all = ratio
        contrast = diff.max(axis=0)
        burnt = plain_win.max(axis=0) >= BURNT_LEVEL
    else:
        flank = np.arange(HALF_WINDOW + 2, HALF_WINDOW + 6)
        above = laser[np.clip(peak_rows[None, :] - flank[:, None], 0, height - 1), cols]
        below = laser[np.clip(peak_rows[None, :] + flank[:, None], 0, height - 1), cols]
        background = np.maximum(above.mean(axis=0), below.mean(axis=0))
        diff = np.maximum(laser_win.astype(np.float64) - background[None, :], 0.0)
        ratio = diff / np.maximum(background[None, :], 8.0)
        found |= (diff.max(axis=0) >= MIN_DIFF) & (ratio.max(axis=0) >= MIN_RATIO)
        win_all = diff
        contrast = diff.max(axis=0)
        burnt = background >= BURNT_LEVEL
    return peak_rows, lo, peak, found, contrast, burnt, win_all


def test_the_stripe_windows_equal_their_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    from bookbot_bt.perception.kernels.stripe import window_kernel

    rng = np.random.default_rng(13)
    for laser, plain in frames:
        height = laser.shape[0]
        # a burnt-out patch, a saturated stripe, rows anywhere (and at the ends)
        laser = laser.copy()
        laser[150:160, 40:120] = 255
        plain = plain.copy()
        plain[300:330, 200:260] = 252
        for other in (plain, None):
            signal = cv2.subtract(laser, other) if other is not None else laser
            summed_t = cv2.boxFilter(cv2.transpose(signal), cv2.CV_32F, (5, 1), normalize=False)
            rows = np.argmax(summed_t, axis=1).astype(np.intp)
            rows[::5] = rng.integers(0, height, len(rows[::5]))
            rows[:3] = (0, 2, height - 1)
            got = window_kernel(
                laser,
                signal,
                other if other is not None else laser,
                summed_t,
                rows,
                200,
                other is not None,
                PLATEAU_ROWS,
                PLATEAU_SHARE,
                HALF_WINDOW,
                float(MIN_DIFF),
                MIN_RATIO,
                float(BURNT_LEVEL),
            )
            want = reference_window(laser, other, summed_t, rows, 200)
            for a, b in zip(got, want, strict=True):
                assert a.shape == b.shape
                assert np.array_equal(a, b)


def reference_brighter(
    laser: NDArray[np.uint8],
    signal: NDArray[Any],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
) -> NDArray[np.intp]:
    """The two clipped runs of a column: the brighter one wins (the numpy form)."""
    height = laser.shape[0]
    rows = np.asarray(rows, np.intp)
    at = np.clip(rows, 0, height - 1)
    clipped = laser[at, cols] >= FULL_SCALE
    if not clipped.any():
        return rows
    # only a column with more saturated pixels than one run around its row can hold two
    sat_count = np.count_nonzero(laser[:, cols[clipped]] >= FULL_SCALE, axis=0)
    todo = np.nonzero(clipped)[0][sat_count >= 2 * SAT_RUN]
    if not len(todo):
        return rows
    k, first, last, width = run_widths(laser, cols[todo])
    middle = (first + last) // 2
    lit = (signal[middle, cols[todo][k]] >= MIN_SIGNAL) & (last - first + 1 <= MAX_RUN)
    k, first, last, width, middle = k[lit], first[lit], last[lit], width[lit], middle[lit]
    if not len(k):
        return rows
    # per column, its two widest runs (runs sorted by column, then width descending)
    order = np.lexsort((-width, k))
    k, first, last, width, middle = k[order], first[order], last[order], width[order], middle[order]
    head = np.append(True, k[1:] != k[:-1])
    rank = np.arange(len(k)) - np.maximum.accumulate(np.where(head, np.arange(len(k)), 0))
    a = np.nonzero(rank == 0)[0]
    b = np.nonzero(rank == 1)[0]
    pair_a = a[np.isin(k[a], k[b])]  # the widest run of each column that has two
    if not len(b):
        return rows
    a_upper = first[pair_a] < first[b]
    upper = np.where(a_upper, pair_a, b)
    lower = np.where(a_upper, b, pair_a)
    diff = np.full(len(cols), np.nan)
    where = todo[k[b]]
    diff[where] = width[upper] - width[lower]
    have = np.isfinite(diff)
    kernel = np.ones(SMOOTH_COLS)
    total = np.convolve(np.where(have, diff, 0.0), kernel, mode="same")
    count = np.convolve(have.astype(np.float64), kernel, mode="same")
    mean = (total / np.maximum(count, 1.0))[where]
    in_upper = (first[upper] <= at[where]) & (at[where] <= last[upper])
    in_lower = (first[lower] <= at[where]) & (at[where] <= last[lower])
    out: NDArray[np.intp] = rows.copy()
    to_upper = in_lower & (mean >= WIDER_ROWS)
    to_lower = in_upper & (mean <= -WIDER_ROWS)
    out[where[to_upper]] = middle[upper][to_upper]
    out[where[to_lower]] = middle[lower][to_lower]
    return out


def test_the_brighter_clipped_run_equals_its_direct_form(
    frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]],
) -> None:
    rng = np.random.default_rng(14)
    moved = 0
    for laser, plain in frames:
        height, width = laser.shape
        laser = laser.copy()
        # pairs of clipped runs (a stripe and its ghost) of random widths and gaps, some
        # runs too long, some unlit (the laser-off frame as bright there)
        for c0 in range(20, width - 40, 37):
            r = int(rng.integers(60, height - 80))
            a, b = int(rng.integers(3, 9)), int(rng.integers(3, 9))
            gap = int(rng.integers(2, 30))
            span = slice(c0, c0 + int(rng.integers(5, 30)))
            laser[r : r + a, span] = 255
            laser[r + a + gap : r + a + gap + b, span] = 255
            laser[r - 1, span] = rng.integers(100, 254)
            if rng.random() < 0.2:
                laser[r + 60 : r + 60 + MAX_RUN + 3, span] = 255
        signal = cv2.subtract(laser, plain)
        cols = np.arange(width)
        rows = np.argmax(laser >= 254, axis=0) + rng.integers(0, 12, width)
        rows[::9] = -3
        got = brighter_clipped(laser, signal, rows, cols)
        want = reference_brighter(laser, signal, rows, cols)
        assert np.array_equal(got, want)
        moved += int(np.count_nonzero(got != rows))
        some = cols[100:300]
        assert np.array_equal(
            brighter_clipped(laser, signal, rows[some], some),
            reference_brighter(laser, signal, rows[some], some),
        )
    assert moved >= 10  # columns moved to the other run


# ------------------------------------------------------------------ the edges' signs
def reference_signs(
    grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, inside: FloatArray
) -> FloatArray:
    """The edges' gradient signs in their numpy form."""
    r = np.arange(-SIGN_HALF_ROWS, SIGN_HALF_ROWS + 1)
    r = r[np.abs(r) > SIGN_SKIP_ROWS]
    c = np.arange(-SIGN_HALF_COLS, SIGN_HALF_COLS + 1)
    rr = np.rint(rows).astype(np.intp)[:, None, None] + r[None, :, None]
    cc = np.rint(cols).astype(np.intp)[:, None, None] + c[None, None, :]
    samples = _ref_gather_int(grad, rr, np.broadcast_to(cc, (len(cols), len(r), len(c))))
    step = samples.sum(axis=2).mean(axis=1) / 8.0
    reversed_ = step * inside < -SIGN_MIN_CONTRAST
    out: FloatArray = np.where(reversed_, -inside, inside)
    return out


def test_the_edge_signs_equal_their_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(15)
    flipped = 0
    for laser, plain in frames:
        for image in (plain, laser):
            rect = sensor.undistort(image)
            grad = np.asarray(cv2.Sobel(rect, cv2.CV_32F, 1, 0, ksize=3), np.float32)
            cols, rows = _anchors(rng, sensor.width, sensor.height)
            inside = np.where(rng.random(len(cols)) < 0.5, 1.0, -1.0)
            got = edge_signs(grad, cols, rows, inside)
            assert np.array_equal(got, reference_signs(grad, cols, rows, inside))
            flipped += int(np.count_nonzero(got != inside))
            one = edge_signs(grad, cols[:1], rows[:1], inside[:1])
            assert np.array_equal(one, reference_signs(grad, cols[:1], rows[:1], inside[:1]))
    assert flipped >= 3  # some edges' signs reversed


def test_the_faces_depths_equal_each_faces_own(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    from bookbot_bt.perception.edges import depths

    rng = np.random.default_rng(16)
    for laser, plain in frames:
        faces = list(analyse(laser, sensor, plain).faces)
        y = rng.uniform(-0.2, 0.2, len(faces))
        want = np.array([f.depth_at(v) for f, v in zip(faces, y, strict=True)])
        assert np.array_equal(depths(faces, y), want)
    with pytest.raises(ValueError, match="2 faces but 1"):
        depths(faces[:2], y[:1])


def reference_decide(
    ev: Any,
    face: Face,
    points: FloatArray,
    width_px: int = 0,
    end_m: tuple[float, float] = (WEAK_END_M, WEAK_END_M),
) -> tuple[FloatArray, ...]:
    """The seams' decision per candidate of one face in its numpy form."""
    z_v, z_s, on, dent_z, broken = ev.z_v, ev.z_s, ev.on, ev.dent_z, ev.broken
    finite_v, finite_s = np.isfinite(z_v), np.isfinite(z_s)
    lines = (z_v >= LINE_SIGMAS).sum(axis=0)
    # placed by the line's own columns (the shifted maxima are flat over 2 SHIFT_PX)
    score = np.nansum(np.clip(ev.z_raw, -2.0, 8.0), axis=0)
    zmin = np.min(np.where(finite_v, z_v, np.inf), axis=0)
    zmed = np.median(np.where(finite_v, z_v, -np.inf), axis=0)
    steps = ((z_s >= STEP_SIGMAS).sum(axis=0) == on) | ((z_s <= -STEP_SIGMAS).sum(axis=0) == on)
    step_score = np.min(np.where(finite_s, np.abs(z_s), np.inf), axis=0)
    step_score = np.where(np.isfinite(step_score), step_score, 0.0)
    # a seam spans every stretch; a title, a rule or a panel only some of them
    strong = (on >= 4) & (lines == on)
    backed = (on >= 4) & (lines >= on - 1) & (zmed >= 2 * LINE_SIGMAS)
    backed &= (dent_z >= DENT_SIGMAS + 2) | broken
    stepped = (on >= 4) & steps & ((dent_z >= DENT_SIGMAS) | (step_score >= 2 * STEP_SIGMAS))
    # or a weaker line in every stretch along a change of cover of one sign (a pattern's
    # edges change sign, a letter's stroke is a line without a step) ...
    one_sign = ((z_s > 0) | ~finite_s).all(axis=0) | ((z_s < 0) | ~finite_s).all(axis=0)
    mean_v = np.nansum(z_v, axis=0) / np.maximum(finite_v.sum(axis=0), 1)
    step_med = np.median(np.where(finite_s, np.abs(z_s), -np.inf), axis=0)
    weak = (on >= SEGMENTS - 1) & (zmin >= WEAK_LINE_SIGMAS) & (mean_v >= LINE_SIGMAS)
    weak &= one_sign & (step_med >= WEAK_STEP_SIGMAS)
    # ... clear of the face's ends by more than a rounded edge's arc: where the arc
    # begins, the cover's shading turns along the whole spine as at a seam
    y_first, y_last = points[face.start, 1], points[face.stop - 1, 1]
    weak &= (y_first - ev.y >= end_m[0]) & (ev.y - y_last >= end_m[1])
    # or, in every stretch, a line or a step of the side's one sign (a seam between two
    # covers of one colour shows its crack; between two colours, a change), clear of the
    # face's ends as above: a title, a rule or a pattern's edge does not span every
    # stretch of the height with one sign
    step_part = np.where(finite_s, np.abs(z_s), np.nan) * np.where(one_sign, 1.0, 0.0)[None, :]
    either = np.fmax(np.where(finite_v, z_v, np.nan), step_part)
    e_min = np.min(np.where(np.isfinite(either), either, np.inf), axis=0)
    e_mean = np.nansum(either, axis=0) / np.maximum(np.isfinite(either).sum(axis=0), 1)
    both = (on == SEGMENTS) & (e_min >= EITHER_SIGMAS) & (e_mean >= EITHER_MEAN_SIGMAS)
    both &= (y_first - ev.y >= end_m[0]) & (ev.y - y_last >= end_m[1])
    if width_px:  # the frame's own border is a step in every stretch
        both &= (ev.centre >= EITHER_BORDER_PX) & (ev.centre <= width_px - 1 - EITHER_BORDER_PX)
    accepted = strong | backed | stepped | weak | both
    evidence = np.where(accepted, score + step_score + 2.0 * dent_z, 0.0)
    return evidence, score, zmin, zmed


def test_the_seams_decision_equals_its_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(17)
    accepted = 0
    for laser, plain in frames:
        result = analyse(laser, sensor, plain)
        faces = list(result.faces)
        rect = sensor.undistort(plain).astype(np.float32)
        rect[~sensor.rectified_valid()] = np.nan
        slopes = rng.uniform(-0.2, 0.2, len(faces))
        for face, slope in zip(faces, slopes, strict=True):
            # seams' lines and a change of cover inside every face
            col, row = result.pixels[(face.start + face.stop) // 2]
            for r in range(sensor.height):
                c = round(col + slope * (r - row))
                if 0 <= c < sensor.width:
                    rect[r, c] *= np.float32(0.6)
                    rect[r, c + 9 : c + 30] += np.float32(12.0)
        rows = result.pixels[:, 1]
        row0 = max(int(rows.min()) - 30, 0)
        for band, start in ((rect, 0), (rect[row0 : int(rows.max()) + 60], row0)):
            args = (band, start, result.points, result.pixels, faces, slopes, sensor.fx)
            for ev in face_evidence(*args):
                for width, ends in ((0, None), (sensor.width, None), (0, (0.006, 0.0065))):
                    extra: tuple[Any, ...] = () if ends is None else (ends,)
                    got = _decide(ev, faces[ev.face], result.points, width, *extra)
                    want = reference_decide(ev, faces[ev.face], result.points, width, *extra)
                    for a, b in zip(got, want, strict=True):
                        assert np.array_equal(a, b)
                    accepted += int(np.count_nonzero(got[0]))
    assert accepted >= 10  # seams accepted, of several kinds


# ------------------------------------------------------------------ the surfaces
def _ref_split_surfaces(
    points: FloatArray, *, step_m: float = SAME_SURFACE_M, depth_step_m: float = DEPTH_STEP_M
) -> list[tuple[int, int]]:
    """Slices of y-sorted (descending) points (N, 3) that lie on one surface each."""
    n = len(points)
    if n == 0:
        return []
    noise = _ref_depth_noise(points[:, 0])
    dy = -np.diff(points[:, 1])
    dx = np.abs(np.diff(points[:, 0]))
    # a step must stand out of the points' own depth noise too (a faint stripe's points
    # scatter by a millimetre or more)
    step = np.maximum(depth_step_m, NOISE_SIGMAS * math.sqrt(2) * np.maximum(noise[1:], noise[:-1]))
    cut = np.nonzero((dy >= step_m) | (dx >= step))[0] + 1
    bounds = np.concatenate([[0], cut, [n]])
    runs = [(int(a), int(b)) for a, b in itertools.pairwise(bounds)]
    out: list[tuple[int, int]] = []
    for start, stop in runs:
        if stop - start < 8 or np.ptp(points[start:stop, 0]) < GROOVE_DEPTH_M:
            out.append((start, stop))  # too short, or too flat for a groove or a corner
            continue
        for a, b in _ref_split_grooves(points, start, stop, noise):
            out.extend(_ref_split_corners(points, a, b, noise))
    return out


def _ref_depth_noise(x: FloatArray) -> FloatArray:
    """Per point, the depth noise (m) of the y-sorted points around it: the robust sigma
    of the second differences over NOISE_POINTS neighbours (a plane's points lie on a
    line, so what is left is noise; a step or a groove touches a few of them only)."""
    n = len(x)
    if n < 3:
        return np.zeros(n)
    d2 = np.abs(x[1:-1] - 0.5 * (x[:-2] + x[2:]))
    d2 = np.concatenate([d2[:1], d2, d2[-1:]])
    half = NOISE_POINTS // 2
    padded = np.pad(d2, half, mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1)
    out: FloatArray = 1.4826 * np.median(windows, axis=1) / math.sqrt(1.5)
    return out


def _ref_split_corners(
    points: FloatArray, start: int, stop: int, noise: FloatArray | None = None
) -> list[tuple[int, int]]:
    """Split a continuous surface where it turns a corner: a spine face that runs on into
    the side face of its book (seen when the book leans or stands off the axis)."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    n = stop - start
    if n < 8:
        return [(start, stop)]
    span = 0.002
    ridx = np.clip(np.searchsorted(-y, -y + span), 0, n - 1)
    lidx = np.clip(np.searchsorted(-y, -y - span, side="right") - 1, 0, n - 1)
    i = np.arange(n)
    valid = (ridx > i) & (lidx < i)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_left = (x - x[lidx]) / (y[lidx] - y)
        s_right = (x[ridx] - x) / (y - y[ridx])
    turn = np.where(valid, np.abs(s_right - s_left), 0.0)
    flat = np.minimum(np.abs(s_left), np.abs(s_right)) < CORNER_FLAT_SLOPE
    # the turn of slopes over `span` either side: sqrt(6) sigma / span of depth noise
    sigma = np.zeros(n) if noise is None else noise[start:stop]
    corner = valid & flat & (turn > np.maximum(CORNER_TURN, NOISE_SIGMAS * 2.45 * sigma / span))
    if not corner.any():
        return [(start, stop)]
    cut = int(np.argmax(np.where(corner, turn, -1.0)))
    if cut < 2 or cut > n - 3:
        return [(start, stop)]
    return _ref_split_corners(points, start, start + cut, noise) + _ref_split_corners(
        points, start + cut, stop, noise
    )


def _ref_split_grooves(
    points: FloatArray, start: int, stop: int, noise: FloatArray | None = None
) -> list[tuple[int, int]]:
    """Split a continuous surface where a groove (touching rounded edges) dents its depth."""
    y, x = points[start:stop, 1], points[start:stop, 0]
    n = stop - start
    if n < 12:
        return [(start, stop)]
    span = 0.0045
    ridx = np.searchsorted(-y, -y + span)  # first point at least span to the right
    lidx = np.searchsorted(-y, -y - span, side="right") - 1  # last point span to the left
    valid = (ridx < n) & (lidx >= 0)
    ridx = np.clip(ridx, 0, n - 1)
    lidx = np.clip(lidx, 0, n - 1)
    bump = x - 0.5 * (x[ridx] + x[lidx])
    sigma = np.zeros(n) if noise is None else noise[start:stop]
    # a point's bump over the mean of two others: sqrt(1.5) sigma of depth noise
    groove = valid & (bump > np.maximum(GROOVE_DEPTH_M, NOISE_SIGMAS * 1.22 * sigma))
    if not groove.any():
        return [(start, stop)]
    # each run of groove points is cut at its deepest point
    change = np.diff(np.concatenate([[0], groove.astype(np.int8), [0]]))
    run_starts, run_stops = np.nonzero(change == 1)[0], np.nonzero(change == -1)[0]
    cuts = [int(a) + int(np.argmax(bump[a:b])) for a, b in zip(run_starts, run_stops, strict=True)]
    out: list[tuple[int, int]] = []
    prev = start
    for c in cuts:
        # the deepest point belongs to neither face
        if start + c > prev:
            out.append((prev, start + c))
        prev = start + c + 1
    if stop > prev:
        out.append((prev, stop))
    return out


def _shelf_points(rng: np.random.Generator) -> FloatArray:
    """Points along y (descending) over faces with grooves, corners, steps and gaps."""
    ys, xs = [], []
    y = 0.12
    x0 = 0.3
    for _ in range(int(rng.integers(4, 9))):
        width = float(rng.uniform(0.006, 0.05))
        n = max(int(width / 0.0004), 3)
        yy = y - np.linspace(0.0, width, n)
        xx = x0 + rng.uniform(-0.2, 0.2) * (yy - yy.mean())
        kind = rng.integers(0, 4)
        if kind == 0:  # a groove in the middle
            xx += 0.003 * np.exp(-(((yy - yy.mean()) / 0.0015) ** 2))
        elif kind == 1:  # a corner into the book's side
            bend = yy < yy.mean()
            xx[bend] += 2.5 * (yy.mean() - yy[bend])
        xx += rng.normal(0.0, float(rng.choice([2e-5, 1e-4, 6e-4])), n)
        ys.append(yy)
        xs.append(xx)
        y = float(yy[-1]) - float(rng.choice([0.0004, 0.001, 0.003, 0.008]))
        x0 += float(rng.choice([0.0, 0.0, 0.002, 0.005, -0.004]))
    yv, xv = np.concatenate(ys), np.concatenate(xs)
    if rng.random() < 0.3:
        yv[5:9] = yv[5]  # points at one y
    if rng.random() < 0.5:
        # a noisy run's y steps back here and there (the searches then run on unsorted y)
        for k in rng.integers(1, len(yv) - 1, 6):
            yv[k], yv[k + 1] = yv[k + 1], yv[k]
    return np.column_stack([xv, yv, np.zeros(len(yv))])


def test_the_surfaces_equal_their_direct_form(
    sensor: SensorModel, frames: list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
) -> None:
    rng = np.random.default_rng(18)
    pieces = 0
    for laser, plain in frames:
        for other in (plain, None):
            points = analyse(laser, sensor, other).points
            assert split_surfaces(points) == _ref_split_surfaces(points)
            pieces += len(split_surfaces(points))
    for _ in range(60):
        points = _shelf_points(rng)
        for kwargs in ({}, {"step_m": 0.004}, {"depth_step_m": 0.001}):
            assert split_surfaces(points, **kwargs) == _ref_split_surfaces(points, **kwargs)
        pieces += len(split_surfaces(points))
    assert split_surfaces(np.zeros((0, 3))) == []
    assert split_surfaces(np.zeros((2, 3))) == _ref_split_surfaces(np.zeros((2, 3)))
    assert pieces >= 200
