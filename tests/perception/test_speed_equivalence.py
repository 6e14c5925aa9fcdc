"""The pipeline's faster forms give the same values, bit for bit, as the direct forms
they replace (kept here as references): the edge-line fit, the stripe's track, the
matched filter, the clipped stripes' centres and the edges' rounding (the seams, the
stripe's windows and clipped runs, the edges' signs and the surfaces: ``test_speed_seams``,
``test_speed_stripe``, ``test_speed_surfaces``).

Inputs are rendered shelves of every variation factor (seeds no benchmark uses) and
anchors both inside the image and at or past its border, where the fast forms fall back
to clamping.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import Face
from bookbot_bt.perception.edge_lines import COARSE_ANGLES, COARSE_OFFSETS, FINE_ROWS
from bookbot_bt.perception.inclination import fit_edge_slopes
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
    saturated_centres,
)
from bookbot_bt.perception.stripe import (
    TRACK_COLS,
    TRACK_ROWS,
    TRACK_SHARE,
    _strongest_track,
)
from tests.perception.speed_refs import FramePairs, row_median
from tests.perception.speed_refs import anchors as _anchors
from tests.perception.speed_refs import gather_int as _ref_gather_int

FloatArray = NDArray[np.float64]


# ------------------------------------------------------------------ reference forms
def _ref_gather(grad: NDArray[np.float32], rows: Any, cols: Any) -> Any:
    h, w = grad.shape
    r = np.rint(rows).astype(np.intp)
    c = np.rint(cols).astype(np.intp)
    inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
    flat = np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)
    return np.where(inside, grad.ravel()[flat], np.float32(0.0))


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


# ------------------------------------------------------------------ the comparisons
def test_the_edge_line_fit_equals_its_direct_form(
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(5)
    for laser, plain in varied_frame_pairs:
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
    varied_frame_pairs: FramePairs,
) -> None:
    for laser, plain in varied_frame_pairs:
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
    varied_frame_pairs: FramePairs,
) -> None:
    rng = np.random.default_rng(8)
    for laser, plain in varied_frame_pairs:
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
    varied_frame_pairs: FramePairs,
) -> None:
    rng = np.random.default_rng(9)
    for laser, _ in varied_frame_pairs:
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
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(11)
    checked = 0
    for laser, plain in varied_frame_pairs:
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
