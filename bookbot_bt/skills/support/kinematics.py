"""`KinematicsPlanner`: the `Planner` of the arm skills over `bookbot_bt.kinematics`.

The model's q holds the base (x, y, yaw), the six arm joints and the two fingers; the arm
driver knows only the six arm joints. This adapter builds the model's q from the devices'
state, asks the kinematics library (`plan_scan_pose`, `plan_extraction`, `plan_return`,
always with the base held where it stands), and hands back arm-only joint vectors and
trajectories in the driver's order.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, JointTrajectory, Pose2D
from bookbot_bt.skills.support.planner import ArmPlan, ShelfPlace

if TYPE_CHECKING:
    from bookbot_bt.kinematics import Robot
    from bookbot_bt.perception.pose import BookPose

#: Height of the camera above the board when scanning: the laser line then crosses the
#: spines about 0.11 m up, on every book from A5 (0.2 m tall) to A4.
SCAN_HEIGHT_M = 0.12

#: With the base held, a view beside the base's line turns the camera toward it by up to
#: this yaw (the arm has no wrist yaw); perception works in the camera's own frame.
MAX_SCAN_YAW_RAD = 0.45


class KinematicsPlanner:
    """Plans for the arm skills with the robot's Pinocchio model."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot

    @property
    def arm_joint_names(self) -> tuple[str, ...]:
        return tuple(self.robot.arm_joint_names)

    def q(self, base: Pose2D, q_arm: FloatArray, gripper_width_m: float = 0.0) -> FloatArray:
        """The model's configuration for the devices' state."""
        return self.robot.configuration(
            (base.x, base.y, base.yaw), [float(v) for v in q_arm], gripper_width_m
        )

    def arm_of(self, q: FloatArray) -> FloatArray:
        out: FloatArray = np.array(q[list(self.robot.arm_indices)], dtype=np.float64)
        return out

    def camera_pose(self, base: Pose2D, q_arm: FloatArray) -> FloatArray:
        pose = self.robot.fk(self.q(base, q_arm), "camera")
        T: FloatArray = np.array(pose.homogeneous, dtype=np.float64)
        return T

    def scan_pose(
        self,
        T_world_shelf: FloatArray,
        y_m: float,
        distance_m: float,
        base: Pose2D,
        q_arm: FloatArray,
    ) -> FloatArray:
        from bookbot_bt.kinematics import plan_scan_pose

        scan = plan_scan_pose(
            self.robot,
            _se3(T_world_shelf),
            y_m=y_m,
            distance_m=distance_m,
            height_m=SCAN_HEIGHT_M,
            base=(base.x, base.y, base.yaw),
            move_base=False,
            q_now=self.q(base, q_arm),
            max_yaw_rad=MAX_SCAN_YAW_RAD,
        )
        return np.array(scan.arm, dtype=np.float64)

    def extraction(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: ShelfPlace,
    ) -> ArmPlan:
        from bookbot_bt.kinematics import plan_extraction

        plan = plan_extraction(
            self.robot,
            self.q(base, q_arm),
            book,
            _se3(T_world_camera),
            self._model(shelf),
            margin_m=margin_m,
        )
        return self._arm_plan(plan, T_world_camera, "extraction")

    def insertion(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: ShelfPlace,
    ) -> ArmPlan:
        from bookbot_bt.kinematics import plan_return

        held = float(book.thickness)
        plan = plan_return(
            self.robot,
            self.q(base, q_arm, held),
            book,
            _se3(T_world_camera),
            self._model(shelf),
            margin_m=margin_m,
        )
        return self._arm_plan(plan, T_world_camera, "return")

    def named_pose(self, name: str) -> FloatArray:
        from bookbot_bt.kinematics import HOME_ARM

        return np.array(HOME_ARM, dtype=np.float64)

    def _model(self, shelf: ShelfPlace) -> Any:
        from bookbot_bt.kinematics import ShelfModel

        return ShelfModel.board(
            _se3(shelf.T_world_shelf),
            length_m=shelf.length_m,
            depth_m=shelf.depth_m,
            clearance_m=shelf.clearance_m,
        )

    def _arm_plan(self, plan: Any, T_world_camera: FloatArray, kind: str) -> ArmPlan:
        """The kinematics' plan as arm-driver trajectories by phase."""
        phases: dict[str, JointTrajectory] = {}
        width = 0.0
        for phase in plan.phases:
            if phase.gripper_width_m is not None and phase.name == "open":
                width = float(phase.gripper_width_m)
            trajectory = phase.trajectory
            if trajectory is None:
                continue
            names = tuple(trajectory.joint_names)
            positions = np.asarray(trajectory.positions, dtype=np.float64)
            columns = [names.index(joint) for joint in self.arm_joint_names]
            phases[phase.name] = JointTrajectory(
                self.arm_joint_names, np.asarray(trajectory.times_s), positions[:, columns]
            )
        return ArmPlan(phases, width or float(plan.opening_m), np.asarray(T_world_camera), kind)


def _se3(T: FloatArray) -> Any:
    import pinocchio as pin

    M = np.asarray(T, dtype=np.float64)
    return pin.SE3(M[:3, :3], M[:3, 3])
