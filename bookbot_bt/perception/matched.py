"""A faint stripe, found by its shape: a matched filter on the laser-on minus laser-off
difference and a threshold on the peak's prominence against the difference's own noise.

The stripe is the only light the laser frame adds: the difference of the two frames is
zero plus noise everywhere else. Across a column the stripe is a narrow ridge (1 to 6 px
wide); along the rows it runs on, nearly level, over every column of one surface. A box
of about the ridge's width in rows (a bank of two, ``MATCH_WIDTHS``, the better taken)
averaged over ``MATCH_COLS`` neighbouring columns (along the stripe) is its matched
filter: it raises the signal-to-noise ratio by about ``sqrt(MATCH_COLS)`` over the
column's own. The noise is measured
on the filtered difference itself (so the blur's correlation of neighbouring pixels is in
it), robustly (the median absolute value: the stripe and a ghost cover a few rows of
hundreds), per block of ``NOISE_BLOCK_COLS`` columns (shot noise grows with the cover's
brightness). A column's prominence is the response at its stripe row minus the mean
response ``FLANK_ROWS`` above and below (a bloom's or a ghost's broad glow is no stripe).

Only the detection uses the filter: the stripe's sub-pixel centre is still measured on the
column's own, unsmoothed profile, so depth (and lean) keep their accuracy.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.order_stats import clamp

FloatArray = NDArray[np.float64]

MATCH_ROWS = 5
#: The bank of ridge widths (rows): a narrow stripe (1-3 px FWHM) and a wider one.
MATCH_WIDTHS = (3, 5)
MATCH_COLS = 5
NOISE_BLOCK_COLS = 32
#: Rows and columns sampled for the noise (every NOISE_ROW_STEP-th row and
#: NOISE_COL_STEP-th column): the filtered pixels are correlated over the boxes anyway.
NOISE_ROW_STEP = 5
NOISE_COL_STEP = 3
FLANK_ROWS = 8
#: A column's own prominence must reach OWN_SNR of its own noise and OWN_SHARE of the
#: matched filter's prominence there.
OWN_SNR = 3.0
OWN_SHARE = 0.5
#: With a laser-off frame, a column also has a stripe where the matched filter's
#: prominence reaches FAINT_SNR noise sigmas (a faint stripe on a dark cover).
FAINT_SNR = 6.0
#: A faint stripe counts in runs of at least MIN_FAINT_RUN columns (about 4 mm at
#: 0.25 m): one or two faint columns beyond a brighter stripe's end are that stripe
#: fading on its edge or blurred past it, not a surface of their own.
MIN_FAINT_RUN = 8
#: Within a faint run, columns down to FAINT_LOW sigmas count (hysteresis) and gaps of up
#: to FAINT_BRIDGE columns do not end the run (the stripe is continuous on one surface).
FAINT_LOW = 3.5
FAINT_BRIDGE = 4
#: A faint column next to brighter stripe columns (within LOCAL_COLS) counts when its
#: contrast is at least LOCAL_SHARE of theirs (their median): the same cover, its stripe
#: dipping under the fixed levels in noise, not a brighter stripe fading on its edge.
LOCAL_COLS = 8
LOCAL_SHARE = 0.4
#: Median absolute value to standard deviation, for normally distributed noise.
MAD_TO_SIGMA = 1.4826
#: A floor on the noise (grey levels): a frame without noise (synthetic, or clipped at
#: black) must not make every rounding residue a stripe.
MIN_SIGMA = 0.25
#: Rows filtered beyond the band of the rows where the fixed levels find the stripe.
BAND_MARGIN = 40


def matched_response(
    diff: NDArray[np.int16], rows: int = MATCH_ROWS
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """The signed difference laser - laser-off (``diff``) averaged over ``rows`` rows (one
    column's own response) and over ``rows`` x MATCH_COLS (the matched filter), grey
    levels."""
    own = np.asarray(
        cv2.boxFilter(diff, cv2.CV_32F, (1, rows), borderType=cv2.BORDER_REFLECT), np.float32
    )
    wide = np.asarray(
        cv2.boxFilter(own, cv2.CV_32F, (MATCH_COLS, 1), borderType=cv2.BORDER_REFLECT),
        np.float32,
    )
    return own, wide


def difference(laser: NDArray[np.uint8], plain: NDArray[np.uint8]) -> NDArray[np.int16]:
    """laser - laser-off, signed (grey levels)."""
    out = np.asarray(cv2.subtract(laser, plain, dtype=cv2.CV_16S), np.int16)
    return out


def response_noise(response: NDArray[np.float32]) -> FloatArray:
    """Per column, the robust standard deviation of the response (grey levels): the median
    absolute value over sampled rows of its block of NOISE_BLOCK_COLS columns (the last
    block takes the columns left over)."""
    return sampled_noise(np.abs(response[::NOISE_ROW_STEP]))


def sampled_noise(sampled: NDArray[np.float32]) -> FloatArray:
    """:func:`response_noise` from the absolute response on its sampled rows (every
    NOISE_ROW_STEP-th row of the band)."""
    width = sampled.shape[1]
    blocks = max(width // NOISE_BLOCK_COLS, 1)
    size = min(NOISE_BLOCK_COLS, width)
    regular = sampled[:, : blocks * size].reshape(len(sampled), blocks, size)
    # every NOISE_COL_STEP-th column of each block: neighbours share the box's rows
    picked = regular[:, :, ::NOISE_COL_STEP].transpose(1, 0, 2).reshape(blocks, -1)
    middle = picked.shape[1] // 2  # the median by one partition (numpy's median costs 5x)
    sigma = np.partition(picked, middle, axis=1)[:, middle]
    per_col = np.repeat(sigma, size)
    if width > blocks * size:  # the columns left over join the last block's estimate
        rest = np.median(sampled[:, (blocks - 1) * size :])
        per_col = np.concatenate(
            [per_col[: (blocks - 1) * size], np.full(width - (blocks - 1) * size, rest)]
        )
    out: FloatArray = np.maximum(per_col * MAD_TO_SIGMA, MIN_SIGMA).astype(np.float64)
    return out


def prominence(
    response: NDArray[np.float32], rows: NDArray[np.intp], cols: NDArray[np.intp]
) -> FloatArray:
    """The response at ``rows`` (one per column of ``cols``) above the mean of its flanks
    FLANK_ROWS above and below (grey levels)."""
    height = response.shape[0]
    up = clamp(rows - FLANK_ROWS, 0, height - 1)
    down = clamp(rows + FLANK_ROWS, 0, height - 1)
    centre = response[rows, cols].astype(np.float64)
    flanks = 0.5 * (response[up, cols].astype(np.float64) + response[down, cols])
    out: FloatArray = centre - flanks
    return out


def wide_at(own: NDArray[np.float32], rows: NDArray[np.intp], cols: Any) -> NDArray[np.float32]:
    """The matched filter (``own`` averaged over MATCH_COLS columns, borders reflected) at
    the pixels (rows, cols) only, as :func:`matched_response` gives it over the whole band:
    the five values' sum is exact in double precision (float32 values of one sign of a few
    hundred grey levels at most), scaled and rounded as OpenCV's box filter does."""
    width = own.shape[1]
    half = MATCH_COLS // 2
    c = np.asarray(cols)[..., None] + np.arange(-half, half + 1)
    c = np.where(c < 0, -c - 1, c)
    c = np.where(c >= width, 2 * width - c - 1, c)
    total = np.take(own.ravel(), rows[..., None] * width + c).astype(np.float64).sum(axis=-1)
    out: NDArray[np.float32] = (total * (1.0 / MATCH_COLS)).astype(np.float32)
    return out


def _prominence(values: NDArray[np.float32]) -> FloatArray:
    """:func:`prominence` from the response at the row and FLANK_ROWS above and below (3, n)."""
    out: FloatArray = values[0].astype(np.float64) - 0.5 * (
        values[1].astype(np.float64) + values[2]
    )
    return out


def stripe_snr(
    laser: NDArray[np.uint8],
    plain: NDArray[np.uint8],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    band: tuple[int, int] | None = None,
) -> FloatArray:
    """Per column, the matched filter's prominence at the stripe's row over its noise,
    the better of the filter bank's widths (MATCH_WIDTHS); 0 where the column's own
    prominence is under OWN_SNR of its own noise or under OWN_SHARE of the filter's
    (beyond the end of a brighter stripe, the filter still averages in that stripe's last
    columns: the column itself shows none). Only the rows of ``band`` (first, last + 1;
    default all) are filtered: rows outside it give 0. The row box runs over the band; the
    column box only where it is read (the noise's sampled rows, the stripe and its flanks):
    the same values as :func:`matched_response` over the band gives there."""
    height = laser.shape[0]
    lo, hi = (0, height) if band is None else (max(band[0], 0), min(band[1], height))
    if hi - lo < 4 * FLANK_ROWS:
        lo, hi = 0, height
    inside = (rows >= lo + FLANK_ROWS) & (rows < hi - FLANK_ROWS)
    diff = difference(laser[lo:hi], plain[lo:hi])
    rows = clamp(rows - lo, 0, hi - lo - 1)
    last = hi - lo - 1
    at = np.stack([rows, clamp(rows - FLANK_ROWS, 0, last), clamp(rows + FLANK_ROWS, 0, last)])
    from bookbot_bt.perception.kernels.matched import snr_kernel

    at = np.ascontiguousarray(at, np.int64)
    cols_i = np.ascontiguousarray(cols, np.int64)
    best = np.zeros(len(cols))
    for width in MATCH_WIDTHS:
        own = np.asarray(
            cv2.boxFilter(diff, cv2.CV_32F, (1, width), borderType=cv2.BORDER_REFLECT),
            np.float32,
        )
        # the column box, the noise and the prominences in one compiled pass
        best = snr_kernel(
            own,
            at,
            cols_i,
            np.ascontiguousarray(inside, np.bool_),
            best,
            NOISE_ROW_STEP,
            NOISE_COL_STEP,
            NOISE_BLOCK_COLS,
            MATCH_COLS,
            MAD_TO_SIGMA,
            MIN_SIGMA,
            OWN_SNR,
            OWN_SHARE,
        )
    return best


def _runs(mask: NDArray[np.bool_]) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """The columns of ``mask`` in runs, gaps of up to FAINT_BRIDGE columns bridged: the
    columns, each one's run and each run's length."""
    idx = np.nonzero(mask)[0]
    run = np.zeros(len(idx), np.intp)
    if len(idx) > 1:
        run[1:] = np.cumsum(np.diff(idx) > FAINT_BRIDGE + 1)
    return idx, run, np.bincount(run)


def faint_runs(snr: FloatArray, candidate: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The faint stripe's columns: ``candidate`` columns with a prominence of at least
    FAINT_LOW sigmas, in runs (gaps of up to FAINT_BRIDGE columns bridged) of at least
    MIN_FAINT_RUN such columns whose median reaches FAINT_SNR sigmas."""
    out = np.zeros(len(candidate), bool)
    idx, run, length = _runs(candidate & (snr >= FAINT_LOW))
    if len(idx) == 0:
        return out
    # every run's median at once: the values sorted within their runs, the middle ones
    ordered = snr[idx][np.lexsort((snr[idx], run))]
    first = np.cumsum(length) - length
    middle = 0.5 * (ordered[first + (length - 1) // 2] + ordered[first + length // 2])
    keep = (length >= MIN_FAINT_RUN) & (middle >= FAINT_SNR)
    out[idx[keep[run]]] = True
    return out


def faint_columns(
    snr: FloatArray, contrast: FloatArray, strong: NDArray[np.bool_]
) -> NDArray[np.bool_]:
    """The columns found only by the matched filter: runs of faint columns of their own
    (:func:`faint_runs`), and faint columns among ``strong`` ones (found by the fixed
    levels) of about their own contrast (the median of the strong columns' within
    LOCAL_COLS), in runs of at least MIN_FAINT_RUN columns of both (a dark cover whose
    stripe dips in and out of the fixed levels). One compiled pass
    (:func:`bookbot_bt.perception.kernels.matched.faint_kernel`)."""
    from bookbot_bt.perception.kernels.matched import faint_kernel

    out: NDArray[np.bool_] = faint_kernel(
        np.ascontiguousarray(snr, np.float64),
        np.ascontiguousarray(contrast, np.float64),
        np.ascontiguousarray(strong, np.bool_),
        FAINT_LOW,
        FAINT_SNR,
        FAINT_BRIDGE,
        MIN_FAINT_RUN,
        LOCAL_COLS,
        LOCAL_SHARE,
    )
    return out
