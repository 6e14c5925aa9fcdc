"""The scan pose and the reach envelope: boards from 0.4 m to 1.1 m above the floor."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from bookbot_bt.kinematics import (
    Box,
    CollisionError,
    NoIKSolution,
    Robot,
    ShelfModel,
    plan_extraction,
    plan_scan_pose,
    scan_camera_pose,
    shelf_frame,
)
from bookbot_bt.kinematics.extraction import GRASP_HEIGHT_M
from tests.kinematics.conftest import feature


@pytest.mark.parametrize("board_z_m", [0.40, 0.50, 0.60, 0.70, 0.80, 0.90, 1.00, 1.10])
def test_envelope_scan_and_extract(robot: Robot, board_z_m: float) -> None:
    """From one base standoff the camera scans, and the hand takes a book, at every height."""
    T = shelf_frame(-1.0, 3.0, 2.0, board_z_m)
    shelf = ShelfModel.board(T)
    scan = plan_scan_pose(robot, T, y_m=0.2, move_base=False, shelf=shelf)
    # The camera frame is parallel to the shelf frame, 0.25 m in front of the spines.
    T_sc = pin.SE3(T).actInv(scan.T_world_camera)
    assert np.allclose(T_sc.rotation, np.eye(3), atol=1e-4)
    assert T_sc.translation == pytest.approx([-0.25, 0.2, 0.12], abs=1e-4)
    assert scan.T_world_camera.translation[2] == pytest.approx(board_z_m + 0.12, abs=1e-4)
    assert robot.within_limits(scan.q)
    plan = plan_extraction(robot, scan.q, feature(0.05, 0.03, 0.1), scan.T_world_camera, shelf)
    grasp = robot.fk(plan.phase("grasp").q_end, "gripper")
    assert plan.grasp_height_m == GRASP_HEIGHT_M
    assert grasp.translation[2] == pytest.approx(board_z_m + GRASP_HEIGHT_M, abs=1e-4)
    # And at the laser line's height, about 0.11 m above the board.
    high = plan_extraction(
        robot, scan.q, feature(0.05, 0.03, 0.1), scan.T_world_camera, shelf, grasp_heights_m=(None,)
    )
    assert high.grasp_height_m == pytest.approx(0.111, abs=0.001)


def test_scan_base_drives_along_the_shelf(robot: Robot) -> None:
    T = shelf_frame(0.0, 0.0, 0.0, 0.7)
    first = plan_scan_pose(robot, T, y_m=0.0)
    second = plan_scan_pose(robot, T, y_m=-0.4)
    assert first.base[2] == pytest.approx(-np.pi / 2)  # driving along -y of the shelf
    assert second.base[0] == pytest.approx(first.base[0])
    assert second.base[1] == pytest.approx(first.base[1] - 0.4)


def test_unreachable_heights(robot: Robot) -> None:
    for board_z_m in (0.0, 1.9):
        T = shelf_frame(0.0, 0.0, 0.0, board_z_m)
        with pytest.raises(NoIKSolution):
            plan_scan_pose(robot, T, move_base=False)


def test_scan_pose_checked_against_the_shelf(robot: Robot) -> None:
    T = shelf_frame(0.0, 0.0, 0.0, 0.7)
    camera = scan_camera_pose(T)
    # A box in the aisle where the hand would be.
    cart = Box("cart", np.array([0.2, 0.2, 0.2]), camera)
    with pytest.raises(CollisionError) as info:
        plan_scan_pose(robot, T, shelf=ShelfModel.board(T).with_boxes([cart]))
    assert info.value.obstacle == "cart"
    assert info.value.link in {
        g.name.rsplit("_", 1)[0] for g in robot.collision_model.geometryObjects
    }
    assert info.value.phase == "scan"
    assert "'cart'" in str(info.value)


def test_beside_a_held_base_the_camera_may_turn_toward_the_place(robot: Robot) -> None:
    T = shelf_frame(1.0, 2.0, 0.4, 0.8)
    base = plan_scan_pose(robot, T, y_m=0.0).base
    with pytest.raises(NoIKSolution):
        plan_scan_pose(robot, T, y_m=0.2, base=base, move_base=False)
    scan = plan_scan_pose(robot, T, y_m=0.2, base=base, move_base=False, max_yaw_rad=0.5)
    T_sc = pin.SE3(T).actInv(scan.T_world_camera)
    assert T_sc.translation == pytest.approx([-0.25, 0.2, 0.12], abs=1e-4)
    assert T_sc.rotation[:, 2] == pytest.approx([0.0, 0.0, 1.0], abs=1e-4)  # still level
    yaw = np.arctan2(T_sc.rotation[1, 0], T_sc.rotation[0, 0])
    assert yaw == pytest.approx(scan.yaw_rad, abs=1e-4)
    assert 0.05 < abs(scan.yaw_rad) < 0.5
    assert scan.base == pytest.approx(base)
