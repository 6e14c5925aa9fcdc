"""The robot in Pinocchio: model, forward and inverse kinematics, and extraction motions.

```python
from bookbot_bt.kinematics import Robot, NoIKSolution, plan_extraction, plan_scan_pose
robot = Robot.load()                                   # the shipped URDF
q = robot.configuration(base=(x, y, yaw), arm=six_angles, gripper_width_m=0.03)
pose = robot.fk(q, "hand")                             # pin.SE3, world frame
q = robot.ik(target, "hand", q0=q, fixed=robot.base_joint_names)
scan = plan_scan_pose(robot, T_world_shelf, y_m=0.1)   # base goal + arm joints
plan = plan_extraction(robot, scan.q, book, T_world_camera, shelf, margin_m=0.004)
plan.phase("swing_down").trajectory                    # ArmTrajectory of j1..j6
```
See docs/kinematics.md.
"""

from bookbot_bt.kinematics.book import BookFeature, BookTarget, book_box, book_target, feature_box
from bookbot_bt.kinematics.collision import CollisionChecker
from bookbot_bt.kinematics.errors import IK_REASONS, CollisionError, NoIKSolution, PlanningError
from bookbot_bt.kinematics.extraction import (
    GRASP_HEIGHT_M,
    TARGET_BOOK,
    ExtractionPlan,
    plan_extraction,
)
from bookbot_bt.kinematics.gripper import FingerGeometry
from bookbot_bt.kinematics.motion import Phase
from bookbot_bt.kinematics.returning import plan_return
from bookbot_bt.kinematics.robot import (
    ARM_JOINTS,
    BASE_JOINTS,
    FINGER_JOINTS,
    HOME_ARM,
    SWING_JOINT,
    WRIST_ROLL_JOINT,
    DeviceState,
    Robot,
)
from bookbot_bt.kinematics.scan import ScanPose, default_base, plan_scan_pose, scan_camera_pose
from bookbot_bt.kinematics.shelf import Box, ShelfModel, shelf_frame
from bookbot_bt.kinematics.trajectory import ArmTrajectory, time_path

__all__ = [
    "ARM_JOINTS",
    "BASE_JOINTS",
    "FINGER_JOINTS",
    "GRASP_HEIGHT_M",
    "HOME_ARM",
    "IK_REASONS",
    "SWING_JOINT",
    "TARGET_BOOK",
    "WRIST_ROLL_JOINT",
    "ArmTrajectory",
    "BookFeature",
    "BookTarget",
    "Box",
    "CollisionChecker",
    "CollisionError",
    "DeviceState",
    "ExtractionPlan",
    "FingerGeometry",
    "NoIKSolution",
    "Phase",
    "PlanningError",
    "Robot",
    "ScanPose",
    "ShelfModel",
    "book_box",
    "book_target",
    "default_base",
    "feature_box",
    "plan_extraction",
    "plan_return",
    "plan_scan_pose",
    "scan_camera_pose",
    "shelf_frame",
    "time_path",
]
