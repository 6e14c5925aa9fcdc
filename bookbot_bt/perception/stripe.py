"""The laser stripe: per image column, its centre row with sub-pixel precision.

Per column the strongest stripe wins (a second, weaker reflection in the same column is
ignored): the column's profile is summed over a few rows and its maximum taken. A column
has a stripe when its brightest laser pixel there reaches the sensor's threshold. The
centre is then estimated on a window around that maximum by one of ``ESTIMATORS``:

- ``"cog"``: centre of gravity of the signal above a fraction of its peak; it is unbiased
  on saturated (flat-topped) profiles. The default, chosen by measurement
  (`bookbot bench perception` prints every estimator's depth error on flat boards).
- ``"gauss"``: the three-point Gaussian (log-parabola) fit; the best on unsaturated
  profiles, biased by flat tops.
- ``"parabola"``: the three-point parabola fit.
- ``"peak"``: the integer row of the maximum (no sub-pixel step).

Without a laser-off frame, the signal is the laser frame minus the cover's level beside
the stripe in the same column (the higher of the means of 4 rows above and 4 below), and
the same share decides where a dark cover still has a stripe.
When the laser-off frame is given, the signal is (laser - laser-off) / laser-off, the
laser's share of the light, which the cover's albedo and its title do not change: dark
inks neither break the stripe nor pull its centre, and a column also has a stripe where
that share is strong (dark covers keep the laser frame alone below the threshold).
A stripe fainter than those fixed levels is found by its shape
(:mod:`bookbot_bt.perception.matched`: ``Stripe.faint``), and with the default estimator
a stripe clipped at full scale over many rows is centred on the middle of that run
(:mod:`bookbot_bt.perception.saturated`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.ghosts import brighter_clipped
from bookbot_bt.perception.matched import BAND_MARGIN, faint_columns, stripe_snr
from bookbot_bt.perception.order_stats import clamp
from bookbot_bt.perception.saturated import saturated_centres

ESTIMATORS = ("cog", "gauss", "parabola", "peak")
HALF_WINDOW = 4
#: The flat top of a wide stripe: rows within PLATEAU_ROWS of the peak whose summed signal
#: reaches PLATEAU_SHARE of it.
PLATEAU_ROWS = 10
PLATEAU_SHARE = 0.9
#: With a laser-off frame, a column also has a stripe where laser minus laser-off reaches
#: MIN_DIFF grey levels and MIN_RATIO times the laser-off level (dark covers and titles
#: keep the laser frame alone below the threshold).
MIN_DIFF = 40
MIN_RATIO = 0.8
#: The stripe's track: a column's peak within TRACK_ROWS rows of where the stripe is
#: strongest over TRACK_COLS columns wins when it is at least TRACK_SHARE of its own peak.
TRACK_COLS = 9
TRACK_ROWS = 3
TRACK_SHARE = 0.5
#: A stripe column counts when the laser frame exceeds the cover by this many grey levels
#: (or it is faint, below).
MIN_CONTRAST = 20
#: A cover at this grey level in the laser-off frame is burnt out: no stripe on it counts.
BURNT_LEVEL = 250


@dataclass(frozen=True)
class Stripe:
    """The stripe's centre per column that has one (read-only arrays of equal length).

    Attributes:
        cols: the image columns (px) with a stripe, increasing.
        rows: the stripe's centre row in each (sub-pixel, px).
        peak: the brightest laser-frame grey level there.
        contrast: how far the laser frame exceeds the cover's own level there (the
            laser-off frame, or the flanks beside the stripe), grey levels.
        burnt: the cover itself is at full scale there (laser-off frame), so the stripe
            cannot be told from it.
        snr: the matched filter's prominence over the noise there
            (:mod:`bookbot_bt.perception.matched`; zeros without the laser-off frame).
        faint: found only by the matched filter (a faint stripe's run of at least
            MIN_FAINT_RUN columns), not by the fixed levels.
    """

    cols: NDArray[np.float64]
    rows: NDArray[np.float64]
    peak: NDArray[np.float64]
    contrast: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    burnt: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, bool))
    snr: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    faint: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, bool))

    def __len__(self) -> int:
        return len(self.cols)


def _read_only(array: NDArray[np.float64]) -> NDArray[np.float64]:
    array.setflags(write=False)
    return array


def _read_only_bool(array: NDArray[np.bool_]) -> NDArray[np.bool_]:
    out = np.array(array, bool)
    out.setflags(write=False)
    return out


def _strongest_track(
    signal_t: NDArray[Any], summed_t: NDArray[Any], cols: NDArray[np.intp]
) -> NDArray[np.intp]:
    """Per column, the row of the strongest stripe: the column's own peak, unless a
    comparable peak (at least TRACK_SHARE of it) lies where the stripe is strongest over
    the TRACK_COLS neighbouring columns. The stripe is a continuous curve across columns
    and a second reflection (a ghost) is weaker along it, though in single columns noise
    and saturation can make the two equal; at a depth step, the neighbours' row holds no
    comparable peak of the column's own and its own peak stays. ``signal_t`` and
    ``summed_t`` are transposed (a row per image column): numpy's reductions and OpenCV's
    box filters run several times faster along rows than down columns. ``cols`` picks
    from the frame's columns, all of which are searched (one compiled pass,
    :func:`bookbot_bt.perception.kernels.stripe.track_kernel`)."""
    from bookbot_bt.perception.kernels.stripe import track_kernel

    # integer sums (at most 9 x 5 x 255) are exact in 16 bits and cheaper than floats
    wide = cv2.boxFilter(signal_t, cv2.CV_16U, (5, TRACK_COLS), normalize=False)
    own = np.argmax(summed_t, axis=1)
    centre = np.argmax(wide, axis=1)
    rows = track_kernel(summed_t, own, centre, TRACK_ROWS, TRACK_SHARE)
    out: NDArray[np.intp] = rows[cols]
    return out


def extract_stripe(
    laser: NDArray[np.uint8],
    threshold: int,
    plain: NDArray[np.uint8] | None = None,
    *,
    estimator: str = "cog",
) -> Stripe:
    """The stripe in an 8-bit frame; ``plain`` is the laser-off frame of the same view."""
    if estimator not in ESTIMATORS:
        raise ValueError(f"unknown stripe estimator {estimator!r} (expected {ESTIMATORS})")
    # laser minus laser-off saturates at 0: negative differences vanish
    signal = cv2.subtract(laser, plain) if plain is not None else laser
    width = signal.shape[1]
    # the frame transposed (a row per image column): the 5-row sums and the searches
    # down each column run along memory (exact integer sums, the same values)
    signal_t = cv2.transpose(signal)
    summed_t = cv2.boxFilter(signal_t, cv2.CV_32F, (5, 1), normalize=False)
    cols = np.arange(width)
    peak_rows = _strongest_track(signal_t, summed_t, cols)
    if plain is not None:
        # two clipped reflections tie in the sums: the wider (brighter) run is the stripe
        # (only where the laser-off frame shows which saturated runs are the laser's)
        peak_rows = brighter_clipped(laser, signal, peak_rows, cols)
    # a wide or burnt-out stripe has a flat top: argmax finds its first row, so the
    # window moves to the middle of the run of rows near the top; then the centre
    # window's levels (one compiled pass: kernels.stripe.window_kernel)
    from bookbot_bt.perception.kernels.stripe import window_kernel

    peak_rows, lo, peak, found, contrast, burnt, win_all = window_kernel(
        laser,
        signal,
        plain if plain is not None else laser,
        summed_t,
        np.ascontiguousarray(peak_rows, np.intp),
        int(threshold),
        plain is not None,
        PLATEAU_ROWS,
        PLATEAU_SHARE,
        HALF_WINDOW,
        float(MIN_DIFF),
        MIN_RATIO,
        float(BURNT_LEVEL),
    )
    offsets = np.arange(2 * HALF_WINDOW + 1)
    if plain is not None:
        # with the laser-off frame, the laser's share of the light, laser-off / laser-on:
        # free of the cover's albedo and its title, so dark inks neither break the stripe
        # nor pull its centre; a faint stripe is found by its shape
        strong_rows = peak_rows[found]
        band = (
            (int(strong_rows.min()) - BAND_MARGIN, int(strong_rows.max()) + BAND_MARGIN + 1)
            if len(strong_rows)
            else None
        )
        snr = stripe_snr(laser, plain, peak_rows, cols, band)
        faint = faint_columns(snr, contrast, found & (contrast >= MIN_CONTRAST))
        found |= faint
    else:
        # no laser-off frame: the cover's level beside the stripe in the same column (both
        # sides must be darker than a stripe: a title's edge is not one)
        snr = np.zeros(width)
        faint = np.zeros(width, bool)
    if not found.any():
        empty = np.zeros(0)
        return Stripe(_read_only(empty), _read_only(empty.copy()), _read_only(empty.copy()))
    win = win_all[:, found]
    base = lo[found].astype(np.float64)
    if estimator == "cog":
        top = win.max(axis=0)
        weight = np.maximum(win - 0.25 * top, 0.0)
        total = weight.sum(axis=0)
        centre = (weight * offsets[:, None]).sum(axis=0) / np.maximum(total, 1e-9)
    else:
        k = np.argmax(win, axis=0)
        k = clamp(k, 1, 2 * HALF_WINDOW - 1)
        j = np.arange(win.shape[1])
        left, mid, right = win[k - 1, j], win[k, j], win[k + 1, j]
        if estimator == "gauss":
            left, mid, right = (np.log(np.maximum(v, 1.0)) for v in (left, mid, right))
        denom = left - 2 * mid + right
        if estimator == "peak":
            shift = np.zeros_like(mid)
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                shift = np.where(denom < -1e-9, 0.5 * (left - right) / denom, 0.0)
            shift = clamp(shift, -1.0, 1.0)
        centre = k + shift
    rows = base + centre
    if estimator == "cog":
        # a stripe clipped over many rows (a white cover, blooming): the run's middle
        clipped = saturated_centres(laser, rows, cols[found])
        rows = np.where(np.isfinite(clipped), clipped, rows)
    burnt_found = np.asarray(burnt[found], bool)
    burnt_found.setflags(write=False)
    return Stripe(
        _read_only(cols[found].astype(np.float64)),
        _read_only(rows.astype(np.float64)),
        _read_only(peak[found]),
        _read_only(np.asarray(contrast[found], np.float64)),
        burnt_found,
        _read_only(np.asarray(snr[found], np.float64)),
        _read_only_bool(faint[found]),
    )
