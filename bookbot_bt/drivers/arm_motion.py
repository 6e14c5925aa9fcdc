"""The arm's goal bookkeeping, without I/O: planned durations, set-points, done or failed.

Pure and clocked by its caller: `DynamixelArm` hands it the measured positions and the
clock's time; it answers with profile speeds, the set-point to stream and the status.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import (
    DONE,
    IDLE,
    RUNNING,
    FloatArray,
    GoalStatus,
    JointTrajectory,
    failed,
)
from bookbot_bt.drivers.joints import JointSpec

#: Slack on the velocity limits for trajectories sampled from smooth curves.
SPEED_SLACK = 1.05


class ArmMotion:
    """The current goal: a point-to-point move or a trajectory being streamed."""

    def __init__(
        self, joints: Sequence[JointSpec], *, goal_tolerance_rad: float, settle_timeout_s: float
    ) -> None:
        self.joints = tuple(joints)
        self.goal_tolerance_rad = goal_tolerance_rad
        self.settle_timeout_s = settle_timeout_s
        self._goal: FloatArray | None = None
        self._trajectory: JointTrajectory | None = None
        self._start_s = 0.0
        self._deadline_s = 0.0
        self._result: GoalStatus | None = None
        self._limits = np.array([joint.max_velocity_radps for joint in self.joints])

    @property
    def idle(self) -> bool:
        return self._goal is None

    def cancel(self) -> None:
        """Forget the goal (status IDLE)."""
        self._goal = None
        self._trajectory = None
        self._result = None

    def start_move(
        self, present: FloatArray, goal: FloatArray, now_s: float, duration_s: float | None
    ) -> FloatArray:
        """Start a synchronised move; returns each joint's speed in rad/s."""
        distance = np.abs(goal - present)
        fastest = float(np.max(distance / self._limits)) if distance.size else 0.0
        if duration_s is None:
            duration_s = fastest
        elif duration_s < fastest * (1 - 1e-9):
            worst = int(np.argmax(distance / self._limits))
            joint = self.joints[worst]
            raise LimitError(
                f"{joint.name} would need {distance[worst] / duration_s:.3f} rad/s to arrive in "
                f"{duration_s:.3f} s (limit {joint.max_velocity_radps:.3f})",
                device="arm",
                joint=joint.name,
            )
        speeds = distance / duration_s if duration_s > 0 else self._limits.copy()
        self._trajectory = None
        self._goal = goal.copy()
        self._start_s = now_s
        self._deadline_s = now_s + duration_s + self.settle_timeout_s
        self._result = None
        return np.maximum(speeds, 1e-3)

    def reorder(self, trajectory: JointTrajectory) -> JointTrajectory:
        """``trajectory`` with its columns in the arm's joint order."""
        names = tuple(joint.name for joint in self.joints)
        if set(trajectory.joint_names) != set(names) or len(trajectory.joint_names) != len(names):
            raise LimitError(
                f"trajectory joints {trajectory.joint_names} are not the arm's {names}",
                device="arm",
            )
        if trajectory.times_s.size == 0:
            raise LimitError("empty trajectory", device="arm")
        columns = [trajectory.joint_names.index(name) for name in names]
        return JointTrajectory(names, trajectory.times_s, trajectory.positions[:, columns])

    def check_speeds(self, trajectory: JointTrajectory) -> None:
        """`LimitError` when a segment of ``trajectory`` is faster than a joint's limit."""
        if trajectory.times_s.size < 2:
            return
        speeds = (
            np.abs(np.diff(trajectory.positions, axis=0)) / np.diff(trajectory.times_s)[:, None]
        )
        ratio = speeds / self._limits
        row, column = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        if ratio[row, column] > SPEED_SLACK:
            joint = self.joints[int(column)]
            raise LimitError(
                f"{joint.name} moves at {speeds[row, column]:.3f} rad/s at "
                f"t={trajectory.times_s[row]:.3f} s (limit {joint.max_velocity_radps:.3f})",
                device="arm",
                joint=joint.name,
            )

    def start_follow(self, trajectory: JointTrajectory, now_s: float) -> None:
        """Start streaming ``trajectory`` (already reordered and checked)."""
        self._trajectory = trajectory
        self._goal = np.array(trajectory.positions[-1])
        self._start_s = now_s - float(trajectory.times_s[0])
        self._deadline_s = self._start_s + trajectory.duration_s + self.settle_timeout_s
        self._result = None

    def setpoint(self, now_s: float) -> FloatArray | None:
        """The set-point to send now, or None when not following a trajectory."""
        trajectory = self._trajectory
        if trajectory is None:
            return None
        elapsed = now_s - self._start_s
        if elapsed >= trajectory.duration_s:
            self._trajectory = None  # the last row goes out once; then we settle
        return trajectory.sample(elapsed)

    def status(self, present: FloatArray, now_s: float) -> GoalStatus:
        """DONE, RUNNING or FAILED (sticky until the next goal) for the measured ``present``."""
        if self._goal is None:
            return IDLE
        if self._result is not None:
            return self._result
        if self._trajectory is not None:
            return RUNNING
        error = np.abs(present - self._goal)
        if float(np.max(error)) <= self.goal_tolerance_rad:
            self._result = DONE
        elif now_s > self._deadline_s:
            worst = int(np.argmax(error))
            self._result = failed(
                f"{self.joints[worst].name} is {error[worst]:.4f} rad from its goal "
                f"{now_s - self._start_s:.2f} s after the start (timed out)"
            )
        else:
            return RUNNING
        return self._result
