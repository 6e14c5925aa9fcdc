"""The robot description: joints, frames, limits, the gripper and the device view."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bookbot_bt.errors import BookbotError, ConfigError
from bookbot_bt.kinematics import ARM_JOINTS, NoIKSolution, PlanningError, Robot


def test_joint_names_and_order(robot: Robot) -> None:
    assert robot.joint_names[:3] == ("base_x", "base_y", "base_yaw")
    assert robot.arm_joint_names == ARM_JOINTS == ("j1", "j2", "j3", "j4", "j5", "j6")
    assert robot.finger_joint_names == ("finger_left", "finger_right")
    assert [robot.index(n) for n in robot.joint_names] == list(range(robot.model.nq))
    assert robot.velocity_limits.shape == (6,)
    assert np.all(robot.velocity_limits > 0)


def test_frames_exist(robot: Robot) -> None:
    for frame in ("hand", "camera", "laser", "gripper", "finger_left_tip", "finger_right_tip"):
        assert frame in robot.frame_names


def test_camera_and_laser_follow_sensor_md(robot: Robot) -> None:
    assert robot.laser_baseline_m == pytest.approx(0.10, abs=1e-9)
    assert np.degrees(robot.laser_tilt_rad) == pytest.approx(20.0, abs=1e-6)
    q = robot.home()
    camera, hand = robot.fk(q, "camera"), robot.fk(q, "hand")
    # The camera looks along the hand's approach axis, its frame parallel to the hand's.
    assert np.allclose(camera.rotation, hand.rotation, atol=1e-12)


def test_gripper_geometry(robot: Robot) -> None:
    g = robot.finger_geometry
    assert robot.max_gripper_opening_m >= 0.06
    assert 0 < g.thickness_m < 0.005 and g.length_m > 0.05 and g.width_m > 0.01
    for width in (0.0, 0.031, robot.max_gripper_opening_m):
        q = robot.configuration((0.0, 0.0, 0.0), robot.split(robot.home()).arm, width)
        left, right = robot.fk(q, "finger_left_tip"), robot.fk(q, "finger_right_tip")
        gripper = robot.fk(q, "gripper")
        # The tips sit on the inner faces, width apart along the gripper's z (left at +z).
        offset = gripper.rotation.T @ (left.translation - right.translation)
        assert offset == pytest.approx([0.0, 0.0, width], abs=1e-12)
        plate_left, _ = robot.finger_plate_poses(q)
        inner = gripper.rotation.T @ (plate_left.translation - gripper.translation)
        assert inner[2] == pytest.approx(width / 2 + g.thickness_m / 2, abs=1e-12)
        assert inner[0] == pytest.approx(g.base_offset_m + g.length_m / 2, abs=1e-12)


def test_configuration_split_round_trip(robot: Robot) -> None:
    rng = np.random.default_rng(4)
    for _ in range(20):
        base = tuple(rng.uniform(-3, 3, 3))
        arm = rng.uniform(robot.lower_limits[3:9], robot.upper_limits[3:9])
        width = float(rng.uniform(0, robot.max_gripper_opening_m))
        q = robot.configuration(base, arm, width)
        state = robot.split(q)
        assert state.base == pytest.approx(base)
        assert state.arm == pytest.approx(arm)
        assert state.gripper_width_m == pytest.approx(width)
        assert not q.flags.writeable and not state.arm.flags.writeable


def test_base_pose_moves_the_robot(robot: Robot) -> None:
    q0 = robot.home()
    q1 = robot.home(base=(1.0, -2.0, np.pi / 2))
    p0 = robot.fk(q0, "hand").translation
    p1 = robot.fk(q1, "hand").translation
    rotated = np.array([-p0[1], p0[0], p0[2]]) + np.array([1.0, -2.0, 0.0])
    assert p1 == pytest.approx(rotated, abs=1e-12)


def test_errors_belong_to_the_tree() -> None:
    assert issubclass(NoIKSolution, BookbotError)
    assert issubclass(PlanningError, BookbotError)


def test_load_bad_path(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such robot description"):
        Robot.load(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/></robot>")
    with pytest.raises(ConfigError, match="no joint"):
        Robot.load(bad)


def test_bad_q_and_frame(robot: Robot) -> None:
    with pytest.raises(ValueError, match="11 values"):
        robot.fk(np.zeros(3), "hand")
    with pytest.raises(KeyError, match="no frame 'elbow'"):
        robot.fk(robot.home(), "elbow")
