"""`KinematicsPlanner`: the `Planner` of the arm skills over `bookbot_bt.kinematics.Robot`.

The model's q holds the base (x, y, yaw), the six arm joints and the two fingers; the arm
driver knows only the six arm joints. This adapter builds the model's q from the devices'
state, asks the kinematics library, and hands back arm-only joint vectors and
trajectories in the driver's order.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from drivers.interfaces import FloatArray, JointTrajectory, Pose2D
from skills.support.extraction import ExtractionPlanner, Segment
from skills.support.planner import ArmPlan
from skills.support.steps import SkillFailed

if TYPE_CHECKING:
    from bookbot_bt.kinematics import Robot
    from bookbot_bt.perception.pose import BookPose

#: Where the laser stripe crosses the spines when scanning, above the board: on every
#: book from A5 (0.2 m tall) to A4, below the rounded tops.
STRIPE_HEIGHT_M = 0.11


class KinematicsPlanner:
    """Plans for the arm skills with the robot's Pinocchio model."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self._extraction: ExtractionPlanner | None = None

    @property
    def arm_joint_names(self) -> tuple[str, ...]:
        return tuple(self.robot.arm_joint_names)

    def q(self, base: Pose2D, q_arm: FloatArray, gripper_width_m: float = 0.0) -> FloatArray:
        """The model's configuration for the devices' state."""
        return self.robot.configuration(
            (base.x, base.y, base.yaw), [float(v) for v in q_arm], gripper_width_m
        )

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
        from skills.support.reach import NoScanPose, scan_configuration

        try:
            q = scan_configuration(
                self.robot,
                self.q(base, q_arm),
                np.asarray(T_world_shelf, dtype=np.float64),
                y_m=y_m,
                spine_x_m=0.0,
                distance_m=distance_m,
                stripe_height_m=STRIPE_HEIGHT_M,
            )
        except NoScanPose as error:
            raise SkillFailed(str(error)) from None
        return self.arm_of(q)

    def arm_of(self, q: FloatArray) -> FloatArray:
        out: FloatArray = np.array(q[list(self.robot.arm_indices)], dtype=np.float64)
        return out

    def extraction(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
    ) -> ArmPlan:
        width_m = float(book.thickness) + margin_m
        plan = getattr(self.robot, "plan_extraction", None)
        if plan is not None:
            return self.arm_plan(
                plan(book, T_world_camera, self.q(base, q_arm), margin_m=margin_m),
                T_world_camera,
                "extraction",
            )
        phases = self._fallback().plan(book, T_world_camera, self.q(base, q_arm), width_m)
        return self.segments(phases, width_m, T_world_camera, "extraction")

    def insertion(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
    ) -> ArmPlan:
        width_m = float(book.thickness) + margin_m
        plan = getattr(self.robot, "plan_return", None)
        if plan is not None:
            return self.arm_plan(
                plan(book, T_world_camera, self.q(base, q_arm), margin_m=margin_m),
                T_world_camera,
                "return",
            )
        phases = self._fallback().plan_return(book, T_world_camera, self.q(base, q_arm), width_m)
        return self.segments(phases, width_m, T_world_camera, "return")

    def _fallback(self) -> ExtractionPlanner:
        if self._extraction is None:
            self._extraction = ExtractionPlanner(self.robot)
        return self._extraction

    def segments(
        self, phases: Mapping[str, Segment], width_m: float, T_world_camera: FloatArray, kind: str
    ) -> ArmPlan:
        """Model-q segments as arm-driver trajectories."""
        arm = list(self.robot.arm_indices)
        out = {
            name: JointTrajectory(self.arm_joint_names, seg.times_s, seg.rows[:, arm])
            for name, seg in phases.items()
        }
        return ArmPlan(out, width_m, np.asarray(T_world_camera), kind)

    def arm_plan(self, plan: Any, T_world_camera: FloatArray, kind: str) -> ArmPlan:
        """The kinematics' plan as arm-driver trajectories by phase."""
        phases: dict[str, JointTrajectory] = {}
        for name, trajectory in plan.phases.items():
            times = np.asarray(trajectory.times_s, dtype=np.float64)
            positions = np.asarray(trajectory.positions, dtype=np.float64)
            if positions.shape[1] == self.robot.model.nq:
                positions = positions[:, list(self.robot.arm_indices)]
            if times.size >= 2 and float(np.max(np.ptp(positions, axis=0))) > 1e-9:
                phases[name] = JointTrajectory(self.arm_joint_names, times, positions)
        width = float(getattr(plan, "gripper_width_m", 0.0))
        return ArmPlan(phases, width, np.asarray(T_world_camera), kind)

    def named_pose(self, name: str) -> FloatArray:
        from bookbot_bt.kinematics.robot import HOME_ARM

        return np.array(HOME_ARM, dtype=np.float64)
