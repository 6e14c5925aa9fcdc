"""Calibration on synthetic chessboards and flat boards rendered with known parameters."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from numpy.typing import NDArray

from bookbot_bt.perception import PerceptionError, SensorModel
from bookbot_bt.perception.calibration import calibrate_camera, calibrate_laser
from bookbot_bt.perception.render import render_chessboard, render_flat_board
from bookbot_bt.perception.render.boards import facing_board


def chessboards(
    sensor: SensorModel, count: int, seed: int = 0
) -> list[tuple[str, NDArray[np.uint8]]]:
    """Chessboard views from varied poses, the board's middle near the optical axis."""
    rng = np.random.default_rng(seed)
    images = []
    for i in range(count):
        T = facing_board(
            float(rng.uniform(0.3, 0.45)),
            yaw=float(rng.uniform(-0.5, 0.5)),
            pitch=float(rng.uniform(-0.4, 0.4)),
            roll=float(rng.uniform(-0.3, 0.3)),
        )
        T[:3, 3] -= T[:3, :3] @ np.array([0.1, 0.0625, 0.0])  # the board's middle
        T[:3, 3] += np.array([0.0, rng.uniform(-0.05, 0.05), rng.uniform(-0.04, 0.04)])
        images.append((f"board{i}.png", render_chessboard(sensor, T, rng, supersample=2)))
    return images


@pytest.fixture(scope="module")
def boards(sensor: SensorModel) -> list[tuple[str, NDArray[np.uint8]]]:
    return chessboards(sensor, 12)


def test_camera_calibration_recovers_the_intrinsics_and_distortion(
    sensor: SensorModel, boards: list[tuple[str, NDArray[np.uint8]]]
) -> None:
    result = calibrate_camera(boards, board=(9, 6), square_m=0.025)
    K = result.camera_matrix
    assert abs(K[0, 0] / sensor.fx - 1) < 0.005
    assert abs(K[1, 1] / sensor.fy - 1) < 0.005
    assert result.rms_px < 0.3
    assert len(result.per_image_px) == len(boards) and not result.rejected
    # distortion reproduced: the lens models bend the same normalised rays alike, in px
    grid = np.mgrid[-0.45:0.45:0.05, -0.38:0.38:0.05].reshape(2, -1).T
    points = np.column_stack([grid, np.ones(len(grid))])
    eye, zero = np.eye(3), np.zeros(3)
    bent_true, _ = cv2.projectPoints(points, zero, zero, eye, sensor.dist_coeffs)
    bent_est, _ = cv2.projectPoints(points, zero, zero, eye, result.dist_coeffs)
    assert np.abs(bent_true - bent_est).max() * sensor.fx < 0.5
    assert np.abs(bent_true - grid[:, None, :]).max() * sensor.fx > 10  # visible distortion


def test_images_without_the_board_are_named_and_skipped(
    boards: list[tuple[str, NDArray[np.uint8]]],
) -> None:
    blank = np.full_like(boards[0][1], 128)
    result = calibrate_camera([*boards[:4], ("blank.png", blank)])
    assert result.rejected == ("blank.png",)
    with pytest.raises(PerceptionError, match=r"blank\.png"):
        calibrate_camera([boards[0], ("blank.png", blank)])


def test_laser_calibration_recovers_the_plane(sensor: SensorModel) -> None:
    rng = np.random.default_rng(4)
    frames = []
    for distance in (0.2, 0.26, 0.33):
        laser, plain = render_flat_board(sensor, facing_board(distance), rng)
        frames.append((f"{distance}.png", laser, plain, distance))
    result = calibrate_laser(sensor, frames)
    angle = math.degrees(math.acos(min(1.0, float(result.normal @ sensor.laser_normal))))
    assert angle < 0.1
    # the plane's depth where the stripe meets spines 0.25 m away
    for y in (-0.1, 0.0, 0.1):
        x_true = _depth_on_plane(sensor.laser_normal, sensor.laser_offset_m, y)
        x_est = _depth_on_plane(result.normal, result.offset_m, y)
        assert abs(x_true - x_est) < 0.0005
    assert result.baseline_m is not None and abs(result.baseline_m - 0.1) < 0.0005
    assert result.tilt_rad is not None and abs(math.degrees(result.tilt_rad) - 20) < 0.1


def _depth_on_plane(normal: NDArray[np.float64], offset: float, y: float) -> float:
    # the point of the plane on the camera ray toward the spines at 0.25 m, lateral y
    ray = np.array([1.0, y / 0.25, -0.009 / 0.25])
    return float(offset / (normal @ ray))


def test_laser_calibration_needs_two_distances(sensor: SensorModel) -> None:
    rng = np.random.default_rng(5)
    laser, plain = render_flat_board(sensor, facing_board(0.25), rng)
    with pytest.raises(PerceptionError, match="two distances"):
        calibrate_laser(sensor, [("a.png", laser, plain, 0.25), ("b.png", laser, plain, 0.25)])
    with pytest.raises(PerceptionError, match="no laser stripe"):
        calibrate_laser(sensor, [("c.png", plain, None, 0.25)])
