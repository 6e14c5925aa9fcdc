"""Spine inclination: edge-line fits and the paper's rectangle on synthetic edges, and the
physical lean with fx != fy through the whole pipeline."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel, locate_books
from bookbot_bt.perception.inclination import fit_edge_slopes, paper_edge_slopes
from bookbot_bt.perception.render import (
    BookBox,
    RenderOptions,
    ShelfScene,
    book_pose,
    ground_truth,
    render_pair,
    scan_pose,
)

H, W = 440, 512


def _band(slope: float, left: float, right: float, seed: int) -> NDArray[np.uint8]:
    """A bright spine between two parallel edges col = c + slope * (row - 220), antialiased."""
    scale = 4
    canvas = np.full((H * scale, W * scale), 40, np.uint8)
    top, bottom = -0.5, H - 0.5

    def x(c: float, row: float) -> int:
        return round((c + slope * (row - 220) + 0.5) * scale)

    poly = np.array(
        [
            [x(left, top), 0],
            [x(right, top), 0],
            [x(right, bottom), H * scale],
            [x(left, bottom), H * scale],
        ],
        np.int32,
    )
    cv2.fillPoly(canvas, [poly], 130)
    image = cv2.resize(canvas, (W, H), interpolation=cv2.INTER_AREA).astype(np.float64)
    image += np.random.default_rng(seed).normal(0, 2.0, image.shape)
    out: NDArray[np.uint8] = np.clip(image, 0, 255).astype(np.uint8)
    return out


@pytest.mark.parametrize("angle_deg", [-30.0, -12.5, 0.0, 4.0, 21.0, 40.0])
def test_edge_fits_recover_the_slope_of_both_edges(angle_deg: float) -> None:
    slope = math.tan(math.radians(angle_deg))
    image = _band(slope, 200.3, 241.8, seed=int(angle_deg * 10) % 97)
    grad = np.asarray(cv2.Sobel(image, cv2.CV_32F, 1, 0, ksize=3), np.float32)
    fits = fit_edge_slopes(
        grad, np.array([200.3, 241.8]), np.array([220.0, 220.0]), np.array([1.0, -1.0])
    )
    errors = np.degrees(np.abs(np.arctan(fits.slope) - math.radians(angle_deg)))
    assert errors.max() < 0.2
    assert np.all(np.abs(fits.col0 - np.array([200.3, 241.8])) < 0.6)


@pytest.mark.parametrize("angle_deg", [-25.0, 0.0, 17.0])
def test_the_papers_rotated_rectangle_is_within_two_degrees(angle_deg: float) -> None:
    slope = math.tan(math.radians(angle_deg))
    image = _band(slope, 200.0, 240.0, seed=5)
    grad = cv2.Sobel(image, cv2.CV_32F, 1, 0, ksize=3)
    edges = (np.abs(grad) > 80).astype(np.uint8)
    k, _ = paper_edge_slopes(edges, np.array([200.0, 240.0]), np.array([220.0, 220.0]))
    assert np.degrees(np.abs(np.arctan(k) - math.radians(angle_deg))).max() <= 2.0


def test_lean_accounts_for_unequal_focal_lengths() -> None:
    sensor = SensorModel.from_projector(
        [[440.0, 0.0, 255.5], [0.0, 560.0, 219.5], [0.0, 0.0, 1.0]], [-0.1, 0.02, 0.0, 0.0, 0.0]
    )
    lean = math.radians(18.0)
    book = BookBox(book_pose(0.0, 0.0, lean, 0.035), 0.035, 0.26, 0.18, title_seed=9)
    neighbour = BookBox(book_pose(0.0, -0.08, 0.0, 0.03), 0.03, 0.24, 0.18, title_seed=2)
    scene = ShelfScene((book, neighbour))
    T = scan_pose(0.02)
    laser, plain = render_pair(scene, T, sensor, np.random.default_rng(3), RenderOptions())
    (truth, _) = ground_truth(scene, T, sensor)
    found = locate_books(laser, sensor, plain)
    first = max(found, key=lambda b: min(b.y_left, truth.y_left) - max(b.y_right, truth.y_right))
    assert abs(math.degrees(first.lean - truth.lean)) < 0.5
    # the image angle alone is off by degrees: fx != fy matters
    image_angle = math.atan(math.tan(first.lean) * sensor.fx / sensor.fy)
    assert abs(math.degrees(image_angle - truth.lean)) > 2.0
