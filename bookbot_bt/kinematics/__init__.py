"""The robot in Pinocchio: model, forward and inverse kinematics, and extraction motions."""

from bookbot_bt.kinematics.errors import CollisionError, NoIKSolution, PlanningError
from bookbot_bt.kinematics.gripper import FingerGeometry
from bookbot_bt.kinematics.robot import (
    ARM_JOINTS,
    BASE_JOINTS,
    FINGER_JOINTS,
    SWING_JOINT,
    DeviceState,
    Robot,
)

__all__ = [
    "ARM_JOINTS",
    "BASE_JOINTS",
    "FINGER_JOINTS",
    "SWING_JOINT",
    "CollisionError",
    "DeviceState",
    "FingerGeometry",
    "NoIKSolution",
    "PlanningError",
    "Robot",
]
