"""Stripe centres: sub-pixel accuracy, saturation, a ghost reflection, gaps, dark inks."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception.stripe import ESTIMATORS, extract_stripe

H, W = 440, 512


def _frames(
    amplitude: float, *, albedo: NDArray[np.float64] | None = None, seed: int = 0
) -> tuple[NDArray[np.uint8], NDArray[np.uint8], NDArray[np.float64]]:
    rng = np.random.default_rng(seed)
    cols = np.arange(W)
    centre = 200.3 + 0.013 * cols + 0.5 * np.sin(cols / 40)
    rows = np.arange(H)[:, None]
    gain = np.ones((H, W)) if albedo is None else albedo
    plain = 100.0 * gain
    stripe = amplitude * gain * np.exp(-0.5 * ((rows - centre[None, :]) / 1.5) ** 2)
    noise = rng.normal(0, 1.5, (2, H, W))
    laser = np.clip(plain + stripe + noise[0] + 0.5, 0, 255).astype(np.uint8)
    plain_img = np.clip(plain + noise[1] + 0.5, 0, 255).astype(np.uint8)
    return laser, plain_img, centre


@pytest.mark.parametrize("estimator", ESTIMATORS)
def test_every_estimator_is_sub_pixel_on_an_unsaturated_stripe(estimator: str) -> None:
    laser, plain, centre = _frames(140.0)
    stripe = extract_stripe(laser, 200, plain, estimator=estimator)
    assert len(stripe) == W
    error = np.abs(stripe.rows - centre[stripe.cols.astype(int)])
    limit = 0.6 if estimator == "peak" else 0.12
    assert np.median(error) < limit


def test_centre_of_gravity_stays_unbiased_when_the_stripe_saturates() -> None:
    laser, plain, centre = _frames(600.0)
    cog = extract_stripe(laser, 200, plain, estimator="cog")
    gauss = extract_stripe(laser, 200, plain, estimator="gauss")
    err_cog = np.abs(cog.rows - centre[cog.cols.astype(int)])
    err_gauss = np.abs(gauss.rows - centre[gauss.cols.astype(int)])
    assert np.median(err_cog) < 0.08
    assert np.median(err_gauss) > 2 * np.median(err_cog)


def test_a_weaker_second_reflection_in_the_same_column_is_ignored() -> None:
    laser, plain, centre = _frames(400.0)
    ghost = laser.astype(np.float64)
    ghost[:, 100:250] += 0.4 * (np.roll(laser, 25, axis=0)[:, 100:250].astype(np.float64) - 100)
    ghosted = np.clip(ghost, 0, 255).astype(np.uint8)
    stripe = extract_stripe(ghosted, 200, plain)
    assert np.abs(stripe.rows - centre[stripe.cols.astype(int)]).max() < 0.5


def test_columns_without_a_stripe_give_no_point() -> None:  # nor the laser-off frame
    laser, plain, _ = _frames(400.0)
    laser[:, 300:350] = plain[:, 300:350]
    stripe = extract_stripe(laser, 200, plain)
    cols = set(stripe.cols.astype(int).tolist())
    assert not cols & set(range(300, 350))
    assert len(cols) == W - 50
    assert len(extract_stripe(plain, 200)) == 0  # the laser-off frame has none


def test_a_dark_title_does_not_break_the_stripe() -> None:
    albedo = np.ones((H, W))
    albedo[:, 200:260] = 0.4  # dark ink across the stripe: the laser frame stays below 200
    laser, plain, centre = _frames(250.0, albedo=albedo)
    assert laser[:, 205:255].max() < 200
    alone = extract_stripe(laser, 200)  # the cover's level beside the stripe tells
    assert set(range(200, 260)) <= set(alone.cols.astype(int).tolist())
    both = extract_stripe(laser, 200, plain)
    assert set(range(200, 260)) <= set(both.cols.astype(int).tolist())
    ink = (both.cols >= 200) & (both.cols < 260)
    assert np.median(np.abs(both.rows[ink] - centre[both.cols[ink].astype(int)])) < 0.15


def test_stripe_arrays_are_read_only() -> None:
    laser, plain, _ = _frames(300.0)
    stripe = extract_stripe(laser, 200, plain)
    with pytest.raises(ValueError):
        stripe.rows[0] = 0.0


def _two_stripes(
    true_rows: NDArray[np.float64], ghost_amp: NDArray[np.float64], seed: int = 3
) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
    """A stripe at ``true_rows`` (amplitude 120) and a ghost 20 rows above it."""
    rng = np.random.default_rng(seed)
    rows = np.arange(H)[:, None]
    plain = np.full((H, W), 60.0)
    stripe = 120.0 * np.exp(-0.5 * ((rows - true_rows[None, :]) / 1.5) ** 2)
    ghost = ghost_amp[None, :] * np.exp(-0.5 * ((rows - true_rows[None, :] + 20) / 1.5) ** 2)
    laser = plain + stripe + ghost + rng.normal(0, 1.5, (H, W))
    return (
        np.clip(laser + 0.5, 0, 255).astype(np.uint8),
        np.clip(plain + rng.normal(0, 1.5, (H, W)) + 0.5, 0, 255).astype(np.uint8),
    )


def test_a_ghost_as_strong_as_the_stripe_in_single_columns_loses_along_the_track() -> None:
    cols = np.arange(W)
    true_rows = np.full(W, 200.0)
    # every other column the ghost outshines the stripe; along the track it is weaker
    ghost_amp = np.where(cols % 2 == 0, 130.0, 80.0)
    laser, plain = _two_stripes(true_rows, ghost_amp)
    stripe = extract_stripe(laser, 255, plain)
    assert len(stripe) == W
    assert np.abs(stripe.rows - 200.0).max() < 0.5


def test_the_track_keeps_each_columns_own_row_at_a_depth_step() -> None:
    cols = np.arange(W)
    true_rows = np.where(cols < W // 2, 200.0, 230.0)
    laser, plain = _two_stripes(true_rows, np.zeros(W))
    stripe = extract_stripe(laser, 255, plain)
    assert len(stripe) == W
    expected = true_rows[stripe.cols.astype(int)]
    assert np.abs(stripe.rows - expected).max() < 0.5
