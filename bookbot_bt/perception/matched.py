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

import cv2
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MATCH_ROWS = 5
#: The bank of ridge widths (rows): a narrow stripe (1-3 px FWHM) and a wider one.
MATCH_WIDTHS = (3, 5)
MATCH_COLS = 5
NOISE_BLOCK_COLS = 32
#: Rows sampled for the noise (every NOISE_ROW_STEP-th): the filtered rows are correlated
#: over MATCH_ROWS anyway.
NOISE_ROW_STEP = 4
FLANK_ROWS = 8
#: A column's own prominence must reach OWN_SNR of its own noise and OWN_SHARE of the
#: matched filter's prominence there.
OWN_SNR = 3.0
OWN_SHARE = 0.5
#: Median absolute value to standard deviation, for normally distributed noise.
MAD_TO_SIGMA = 1.4826
#: A floor on the noise (grey levels): a frame without noise (synthetic, or clipped at
#: black) must not make every rounding residue a stripe.
MIN_SIGMA = 0.25


def matched_response(
    laser: NDArray[np.uint8], plain: NDArray[np.uint8], rows: int = MATCH_ROWS
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """The signed difference laser - laser-off averaged over ``rows`` rows (one column's
    own response) and over ``rows`` x MATCH_COLS (the matched filter), grey levels."""
    diff = cv2.subtract(laser, plain, dtype=cv2.CV_16S)
    own = np.asarray(
        cv2.boxFilter(diff, cv2.CV_32F, (1, rows), borderType=cv2.BORDER_REFLECT), np.float32
    )
    wide = np.asarray(
        cv2.boxFilter(own, cv2.CV_32F, (MATCH_COLS, 1), borderType=cv2.BORDER_REFLECT),
        np.float32,
    )
    return own, wide


def response_noise(response: NDArray[np.float32]) -> FloatArray:
    """Per column, the robust standard deviation of the response (grey levels): the median
    absolute value over sampled rows of its block of NOISE_BLOCK_COLS columns."""
    width = response.shape[1]
    sampled = np.abs(response[::NOISE_ROW_STEP])
    blocks = -(-width // NOISE_BLOCK_COLS)
    padded = np.full((sampled.shape[0], blocks * NOISE_BLOCK_COLS), np.nan, np.float32)
    padded[:, :width] = sampled
    per_block = padded.reshape(sampled.shape[0], blocks, NOISE_BLOCK_COLS).transpose(1, 0, 2)
    sigma = np.nanmedian(per_block.reshape(blocks, -1), axis=1) * MAD_TO_SIGMA
    out: FloatArray = np.maximum(np.repeat(sigma, NOISE_BLOCK_COLS)[:width], MIN_SIGMA).astype(
        np.float64
    )
    return out


def prominence(
    response: NDArray[np.float32], rows: NDArray[np.intp], cols: NDArray[np.intp]
) -> FloatArray:
    """The response at ``rows`` (one per column of ``cols``) above the mean of its flanks
    FLANK_ROWS above and below (grey levels)."""
    height = response.shape[0]
    up = np.clip(rows - FLANK_ROWS, 0, height - 1)
    down = np.clip(rows + FLANK_ROWS, 0, height - 1)
    centre = response[rows, cols].astype(np.float64)
    flanks = 0.5 * (response[up, cols].astype(np.float64) + response[down, cols])
    out: FloatArray = centre - flanks
    return out


def stripe_snr(
    laser: NDArray[np.uint8],
    plain: NDArray[np.uint8],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
) -> FloatArray:
    """Per column, the matched filter's prominence at the stripe's row over its noise,
    the better of the filter bank's widths (MATCH_WIDTHS); 0 where the column's own
    prominence is under OWN_SNR of its own noise or under OWN_SHARE of the filter's
    (beyond the end of a brighter stripe, the filter still averages in that stripe's last
    columns: the column itself shows none)."""
    best = np.zeros(len(cols))
    for width in MATCH_WIDTHS:
        own, wide = matched_response(laser, plain, width)
        own_prom = prominence(own, rows, cols)
        wide_prom = prominence(wide, rows, cols)
        snr = wide_prom / response_noise(wide)[cols]
        alone = own_prom >= OWN_SNR * response_noise(own)[cols]
        alone &= own_prom >= OWN_SHARE * wide_prom
        best = np.maximum(best, np.where(alone, snr, 0.0))
    return best
