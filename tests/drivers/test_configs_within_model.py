"""The shipped example configs never allow a joint more than the robot description does."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from bookbot_bt.kinematics import Robot

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", ["robot-hardware.example.yaml", "robot-emulator.yaml"])
def test_joint_limits_lie_within_the_urdf(name: str) -> None:
    robot = Robot.load()
    model = robot.model
    joints = yaml.safe_load((ROOT / "docs" / name).read_text())["devices"]["arm"]["joints"]
    assert sorted(joints) == sorted(robot.arm_joint_names)
    for joint, params in joints.items():
        index = model.getJointId(joint)
        q = model.joints[index].idx_q
        v = model.joints[index].idx_v
        low, high = model.lowerPositionLimit[q], model.upperPositionLimit[q]
        assert low - 1e-9 <= params["min_rad"] < params["max_rad"] <= high + 1e-9, joint
        assert params["max_velocity_radps"] <= model.velocityLimit[v] + 1e-9, joint
