"""Ghosts of a clipped stripe: on a white cover under a strong laser both the stripe and its
weaker second reflection saturate; the wider (brighter) clipped run is the stripe."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception.ghosts import brighter_clipped
from bookbot_bt.perception.stripe import extract_stripe
from tests.perception.speed_refs import run_widths

H, W = 440, 512


def _white_cover(
    ghost_gain: float, shift_px: int, *, seed: int = 0
) -> tuple[NDArray[np.uint8], NDArray[np.uint8], NDArray[np.float64]]:
    """A white cover (laser-off 205 grey levels, a lighting gradient down the frame), a
    stripe of 8 times full scale, a ghost ``ghost_gain`` of it ``shift_px`` rows away in
    columns 100-300."""
    rng = np.random.default_rng(seed)
    cols = np.arange(W)
    centre: NDArray[np.float64] = 240.2 + 0.004 * cols.astype(np.float64)
    rows = np.arange(H)[:, None]
    # brighter toward the top: the ghost above the stripe sits on a brighter cover
    plain = 205.0 + 0.05 * (H - rows) * np.ones((1, W))
    stripe = 8 * 255.0 * np.exp(-0.5 * ((rows - centre[None, :]) / 1.8) ** 2)
    ghost = np.zeros((H, W))
    ghost[:, 100:300] = ghost_gain * np.roll(stripe, shift_px, axis=0)[:, 100:300]
    noise = rng.normal(0, 1.5, (2, H, W))
    laser = np.clip(plain + stripe + ghost + noise[0] + 0.5, 0, 255).astype(np.uint8)
    plain_img = np.clip(plain + noise[1] + 0.5, 0, 255).astype(np.uint8)
    return laser, plain_img, centre


@pytest.mark.parametrize(("gain", "shift"), [(0.6, -14), (0.4, -25), (0.5, 16), (0.3, 30)])
def test_a_clipped_ghost_beside_a_clipped_stripe_is_not_taken(gain: float, shift: int) -> None:
    laser, plain, centre = _white_cover(gain, shift)
    # both clip in the ghost's columns: two saturated runs of four rows or more
    assert len(run_widths(laser, np.array([200]))[0]) == 2
    stripe = extract_stripe(laser, 200, plain)
    assert len(stripe) == W
    error = np.abs(stripe.rows - centre[stripe.cols.astype(int)])
    assert error.max() < 0.5


def test_a_column_keeps_its_row_without_a_wider_clipped_run() -> None:
    laser, plain, centre = _white_cover(0.0, 0)
    rows = np.rint(centre).astype(np.intp)
    cols = np.arange(W)
    assert np.array_equal(brighter_clipped(laser, laser - plain, rows, cols), rows)


def test_a_burnt_out_region_is_no_stripe_however_wide() -> None:
    laser, plain, centre = _white_cover(0.0, 0)
    # a lamp above burns out rows 0-60 in both frames: wide, but the laser adds nothing
    laser[:60], plain[:60] = 255, 255
    rows = np.rint(centre).astype(np.intp)
    cols = np.arange(W)
    signal = np.asarray(np.clip(laser.astype(np.int16) - plain, 0, 255), np.uint8)
    assert np.array_equal(brighter_clipped(laser, signal, rows, cols), rows)
    error = np.abs(extract_stripe(laser, 200, plain).rows - centre)
    assert error.max() < 0.5


def test_the_run_widths_count_the_neighbours_share_of_full_scale() -> None:
    column = np.full((20, 1), 100, np.uint8)
    column[5:11] = 255  # a run of 6 rows; its neighbours reach half way to full scale
    column[4], column[11] = 177, 177
    k, first, last, width = run_widths(column, np.array([0]))
    assert (k.tolist(), first.tolist(), last.tolist()) == ([0], [5], [10])
    assert width[0] == pytest.approx(6.0)  # both neighbours at the floor: nothing added
    column[11] = 100
    width = run_widths(column, np.array([0]))[3]
    assert width[0] == pytest.approx(6.0 + 77 / 154)
