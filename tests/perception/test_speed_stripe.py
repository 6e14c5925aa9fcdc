"""The stripe's windows and clipped runs, the edges' signs and the faces' depths in their
fast forms give the same values, bit for bit, as their numpy forms (kept here).

Inputs are rendered shelves of every variation factor (seeds no benchmark uses), with
clipped runs and burnt patches painted in, and anchors inside the image and past it.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.ghosts import (
    MAX_RUN,
    MIN_SIGNAL,
    SMOOTH_COLS,
    WIDER_ROWS,
    brighter_clipped,
)
from bookbot_bt.perception.inclination import (
    SIGN_HALF_COLS,
    SIGN_HALF_ROWS,
    SIGN_MIN_CONTRAST,
    SIGN_SKIP_ROWS,
    edge_signs,
)
from bookbot_bt.perception.locate import analyse
from bookbot_bt.perception.saturated import (
    FULL_SCALE,
    SAT_RUN,
)
from bookbot_bt.perception.stripe import (
    BURNT_LEVEL,
    HALF_WINDOW,
    MIN_DIFF,
    MIN_RATIO,
    PLATEAU_ROWS,
    PLATEAU_SHARE,
)
from tests.perception.speed_refs import FramePairs, leading, run_widths
from tests.perception.speed_refs import anchors as _anchors
from tests.perception.speed_refs import gather_int as _ref_gather_int

FloatArray = NDArray[np.float64]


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
    varied_frame_pairs: FramePairs,
) -> None:
    from bookbot_bt.perception.kernels.stripe import window_kernel

    rng = np.random.default_rng(13)
    for laser, plain in varied_frame_pairs:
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
    varied_frame_pairs: FramePairs,
) -> None:
    rng = np.random.default_rng(14)
    moved = 0
    for laser, plain in varied_frame_pairs:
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
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(15)
    flipped = 0
    for laser, plain in varied_frame_pairs:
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
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    from bookbot_bt.perception.edges import depths

    rng = np.random.default_rng(16)
    for laser, plain in varied_frame_pairs:
        faces = list(analyse(laser, sensor, plain).faces)
        y = rng.uniform(-0.2, 0.2, len(faces))
        want = np.array([f.depth_at(v) for f, v in zip(faces, y, strict=True)])
        assert np.array_equal(depths(faces, y), want)
    with pytest.raises(ValueError, match="2 faces but 1"):
        depths(faces[:2], y[:1])
