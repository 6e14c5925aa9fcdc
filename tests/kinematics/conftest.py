"""Shared fixtures: the shipped robot, a board with books, a scan pose and its features."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from bookbot_bt.kinematics import Robot, ShelfModel, feature_box, plan_scan_pose, shelf_frame
from bookbot_bt.kinematics.scan import ScanPose


@dataclass(frozen=True)
class Feature:
    """A stand-in for perception's BookPose (SENSOR.md fields, camera frame)."""

    y_left: float
    y_right: float
    spine_x: float
    lean: float
    thickness: float


def feature(
    y_centre_m: float, thickness_m: float, lean_rad: float = 0.0, spine_x_m: float = 0.25
) -> Feature:
    """A book whose mid-plane crosses the laser line at ``y_centre_m``."""
    width = thickness_m / np.cos(lean_rad)
    return Feature(y_centre_m + width / 2, y_centre_m - width / 2, spine_x_m, lean_rad, thickness_m)


@dataclass(frozen=True)
class Scene:
    """A board, the scan pose in front of it, a target book and its two neighbours."""

    T_world_shelf: Any
    shelf: ShelfModel
    scan: ScanPose
    book: Feature
    neighbours: tuple[Feature, Feature]
    gap_m: float


def make_scene(
    robot: Robot,
    *,
    board_z_m: float = 0.7,
    lean_rad: float = 0.1,
    thickness_m: float = 0.03,
    y_centre_m: float = 0.02,
    gap_m: float = 0.006,
) -> Scene:
    T = shelf_frame(2.0, 1.0, 0.3, board_z_m)
    board = ShelfModel.board(T, clearance_m=0.34)
    scan = plan_scan_pose(robot, T, shelf=board)
    book = feature(y_centre_m, thickness_m, lean_rad)
    half = thickness_m / 2
    left_t, right_t = 0.025, 0.04
    left = feature(
        y_centre_m + (half + gap_m + left_t / 2) / np.cos(lean_rad), left_t, lean_rad, 0.245
    )
    right = feature(
        y_centre_m - (half + gap_m + right_t / 2) / np.cos(lean_rad), right_t, lean_rad, 0.255
    )
    boxes = [
        feature_box(robot, f, scan.T_world_camera, T, name)
        for f, name in ((left, "left_book"), (right, "right_book"))
    ]
    return Scene(T, board.with_boxes(boxes), scan, book, (left, right), gap_m)


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot.load()


@pytest.fixture(scope="session")
def scene(robot: Robot) -> Scene:
    return make_scene(robot)
