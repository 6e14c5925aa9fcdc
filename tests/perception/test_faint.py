"""Faint and clipped stripes, the points' order, and edges of dark books, on small
synthetic frames with known answers."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception.inclination import edge_signs
from bookbot_bt.perception.locate import surface_order
from bookbot_bt.perception.matched import (
    difference,
    faint_runs,
    matched_response,
    response_noise,
    stripe_snr,
)
from bookbot_bt.perception.saturated import saturated_centres
from bookbot_bt.perception.stripe import MIN_DIFF, extract_stripe

H, W = 440, 512


def _to8(image: NDArray[np.float64]) -> NDArray[np.uint8]:
    out: NDArray[np.uint8] = np.clip(image + 0.5, 0, 255).astype(np.uint8)
    return out


def _faint(
    amplitude: float, sigma_px: float, noise: float, *, seed: int = 0, cover: float = 12.0
) -> tuple[NDArray[np.uint8], NDArray[np.uint8], NDArray[np.float64]]:
    """A dark cover (``cover`` grey levels) with a stripe of ``amplitude`` over it, its
    profile a Gaussian of ``sigma_px``, in read noise of ``noise`` grey levels."""
    rng = np.random.default_rng(seed)
    cols = np.arange(W)
    centre = 220.4 + 0.02 * cols
    rows = np.arange(H)[:, None]
    stripe = amplitude * np.exp(-0.5 * ((rows - centre[None, :]) / sigma_px) ** 2)
    laser = cover + stripe + rng.normal(0, noise, (H, W))
    plain = cover + rng.normal(0, noise, (H, W))
    return _to8(laser), _to8(plain), centre.astype(np.float64)


def test_the_noise_is_measured_on_the_difference_itself() -> None:
    laser, plain, _ = _faint(20.0, 1.2, 5.0)
    own, wide = matched_response(difference(laser, plain))
    # five rows average sqrt(2) x 5 grey levels of noise down by sqrt(5); five columns more
    assert np.median(response_noise(own)) == pytest.approx(5.0 * np.sqrt(2 / 5), rel=0.15)
    assert np.median(response_noise(wide)) == pytest.approx(5.0 * np.sqrt(2 / 25), rel=0.15)


@pytest.mark.parametrize("sigma_px", [0.6, 1.5, 2.5])  # FWHM 1.4 to 6 px
def test_a_faint_stripe_is_found_by_its_shape_and_centred_without_bias(sigma_px: float) -> None:
    # 22 grey levels over 5 of noise: under the fixed levels (MIN_DIFF), 4 sigmas a pixel
    amplitude = 22.0 if sigma_px > 1.0 else 36.0
    laser, plain, centre = _faint(amplitude, sigma_px, 5.0)
    assert amplitude < MIN_DIFF
    stripe = extract_stripe(laser, 200, plain)
    assert len(stripe) >= 0.8 * W  # single columns lost to the noise are bridged
    assert stripe.faint.mean() > 0.5  # most by the matched filter alone
    if sigma_px > 1.0:
        assert np.diff(stripe.cols).max() <= 3
    error = stripe.rows - centre[stripe.cols.astype(int)]
    assert abs(np.median(error)) < 0.1  # no bias: depth and lean keep their accuracy
    assert np.median(np.abs(error)) < 0.8


def test_noise_alone_gives_no_faint_stripe() -> None:
    laser, plain, _ = _faint(0.0, 1.5, 5.0, seed=4)
    stripe = extract_stripe(laser, 200, plain)
    assert len(stripe) <= 3  # no run of faint columns: at most a stray column or two


def test_a_column_beyond_a_bright_stripes_end_is_not_faint() -> None:
    laser, plain, _ = _faint(150.0, 1.2, 3.0, seed=2)
    laser[:, 260:] = plain[:, 260:]  # the stripe ends at column 259
    rows = np.full(W, 220, np.intp)
    cols = np.arange(W)
    snr = stripe_snr(laser, plain, rows + (0.02 * cols).astype(np.intp), cols)
    assert snr[250] > 50
    assert (snr[261:266] == 0).all()  # the box still sees the stripe, the column does not


def test_faint_runs_bridge_short_gaps_and_drop_short_runs() -> None:
    snr = np.zeros(60)
    snr[5:25] = 8.0
    snr[12:14] = 1.0  # a gap of two columns inside the run
    snr[40:45] = 9.0  # too short a run
    faint = faint_runs(snr, np.ones(60, bool))
    assert faint[5:12].all() and faint[14:25].all()
    assert not faint[12:14].any() and not faint[40:45].any()


def test_a_clipped_stripe_is_centred_on_its_run_of_saturated_rows() -> None:
    rows = np.arange(H)[:, None]
    cols = np.arange(W)
    centre = (200.3 + 0.05 * cols).astype(np.float64)
    # a white cover and a strong, blooming stripe: 255 over about 15 rows
    profile = 220.0 + 400.0 * np.exp(-0.5 * ((rows - centre[None, :]) / 4.0) ** 2)
    rng = np.random.default_rng(5)
    laser = np.clip(profile + rng.normal(0, 6.0, (H, W)), 0, 255).astype(np.uint8)
    found = saturated_centres(laser, centre + 3.0, cols)  # the estimate 3 rows off
    assert np.isfinite(found).all()
    assert np.median(np.abs(found - centre)) < 0.35
    plain = np.clip(220.0 + rng.normal(0, 6.0, (H, W)), 0, 255).astype(np.uint8)
    stripe = extract_stripe(laser, 200, plain)
    assert np.median(np.abs(stripe.rows - centre[stripe.cols.astype(int)])) < 0.35


def test_points_far_behind_do_not_interleave_with_the_spines_in_front() -> None:
    # a spine at 0.25 m over columns 100-199, the back wall at 0.55 m over columns
    # 200-299: at twice the depth, the wall's y overlaps the spine's
    cols = np.arange(100.0, 300.0)
    depth = np.where(cols < 200, 0.25, 0.55)
    y = -depth * (cols - 256.0) / 490.0
    points = np.column_stack([depth, y, np.zeros(len(cols))])
    pixels = np.column_stack([cols, np.full(len(cols), 240.0)])
    order = surface_order(points, pixels)
    sorted_depth = depth[order]
    assert (sorted_depth[:100] == 0.25).all() and (sorted_depth[100:] == 0.55).all()
    assert (np.diff(points[order[:100], 1]) < 0).all()  # along y within each surface
    assert np.argsort(-y[:100]).tolist() == order[:100].tolist()


def test_a_dark_books_edges_have_the_gradient_of_its_darkness() -> None:
    image = np.full((120, 200), 120.0, np.float32)
    image[:, 80:120] = 10.0  # a dark spine between bright neighbours
    grad = np.asarray(cv2.Sobel(image, cv2.CV_32F, 1, 0, ksize=3), np.float32)
    signs = edge_signs(grad, np.array([80.0, 120.0]), np.array([60.0, 60.0]), np.array([1.0, -1]))
    assert signs.tolist() == [-1.0, 1.0]  # its left edge darkens, its right edge brightens
    bright = np.full((120, 200), 10.0, np.float32)
    bright[:, 80:120] = 120.0
    grad = np.asarray(cv2.Sobel(bright, cv2.CV_32F, 1, 0, ksize=3), np.float32)
    signs = edge_signs(grad, np.array([80.0, 120.0]), np.array([60.0, 60.0]), np.array([1.0, -1]))
    assert signs.tolist() == [1.0, -1.0]
