"""The simulated arm: tracks joint goals and trajectories within the model's limits.

The joints follow a reference (a synchronised smooth move for ``move_to``, linear
interpolation for ``follow``) with each joint's speed clipped to the robot description's
velocity limit, so a reference that asks for more lags behind. The encoders read the true
joint angles. What they do not see is the slow wavering of the hand (the paper's main
failure source, section 3.3): a translation of every hand frame by a sum of slow sines,
a few millimetres per axis, with phases and periods drawn from the seed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import (
    DONE,
    IDLE,
    RUNNING,
    Arm,
    FloatArray,
    GoalStatus,
    JointTrajectory,
    failed,
)
from bookbot_bt.drivers.sim.geometry import frozen

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: A goal is done when every joint is this close to its end, rad.
GOAL_TOLERANCE_RAD = 1e-3
#: A move's duration is this times the slowest joint's distance over its speed limit
#: (a smoothstep's peak speed is 1.5 times its mean speed).
SMOOTHSTEP_PEAK = 1.5


class Waver:
    """The hand's slow wavering: per axis, two sines of seeded phase and period."""

    def __init__(self, rng: np.random.Generator, amplitude_m: float, period_s: float) -> None:
        self.amplitude_m = amplitude_m
        self.periods = period_s * rng.uniform(0.6, 1.6, size=(3, 2))
        self.phases = rng.uniform(0.0, 2.0 * math.pi, size=(3, 2))
        self.weights = rng.uniform(0.5, 1.0, size=(3, 2))
        self.weights /= self.weights.sum(axis=1, keepdims=True)

    def offset(self, t_s: float) -> FloatArray:
        """The hand's displacement (x, y, z) in the world at time ``t_s``, metres."""
        angles = 2.0 * math.pi * t_s / self.periods + self.phases
        out: FloatArray = self.amplitude_m * (self.weights * np.sin(angles)).sum(axis=1)
        return out


class SimArm(Arm):
    """The arm of the simulated robot, stepped by the world."""

    def __init__(self, world: SimWorld, start: FloatArray) -> None:
        robot = world.robot
        self.world = world
        self._names = tuple(robot.arm_joint_names)
        indices = list(robot.arm_indices)
        self.lower = np.asarray(robot.lower_limits)[indices]
        self.upper = np.asarray(robot.upper_limits)[indices]
        self.speed_limits = np.asarray(robot.velocity_limits, dtype=np.float64)
        self.q: FloatArray = np.array(start, dtype=np.float64)
        self.qd = np.zeros(len(self._names))
        self._start = self.q.copy()
        self._goal: FloatArray | None = None
        self._t0 = 0.0
        self._duration = 0.0
        self._trajectory: JointTrajectory | None = None
        self._status: GoalStatus = IDLE

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self._names

    def _check(self, positions: FloatArray) -> None:
        for i, name in enumerate(self._names):
            if not self.lower[i] - 1e-9 <= positions[i] <= self.upper[i] + 1e-9:
                raise LimitError(
                    f"{name} goal {positions[i]:.4f} rad outside"
                    f" [{self.lower[i]:.4f}, {self.upper[i]:.4f}]",
                    device=self.name,
                    joint=name,
                )

    def move_to(self, positions: Sequence[float], *, duration_s: float | None = None) -> None:
        goal = np.array(positions, dtype=np.float64)
        if goal.shape != (len(self._names),):
            raise ValueError(f"move_to needs {len(self._names)} positions")
        self._check(goal)
        fastest = SMOOTHSTEP_PEAK * float(np.max(np.abs(goal - self.q) / self.speed_limits))
        self._start = self.q.copy()
        self._goal = goal
        self._trajectory = None
        self._t0 = self.world.now_s
        self._duration = max(fastest, duration_s or 0.0, 0.02)
        self._status = RUNNING
        self.world.mark("move")

    def follow(self, trajectory: JointTrajectory) -> None:
        if set(trajectory.joint_names) != set(self._names):
            raise ValueError(f"trajectory joints {trajectory.joint_names} != {self._names}")
        order = [trajectory.joint_names.index(name) for name in self._names]
        positions = np.asarray(trajectory.positions)[:, order]
        for row in positions:
            self._check(row)
        times = np.asarray(trajectory.times_s)
        if times.size >= 2:
            speeds = np.abs(np.diff(positions, axis=0)) / np.diff(times)[:, None]
            worst = np.max(speeds / self.speed_limits, axis=0)
            j = int(np.argmax(worst))
            if worst[j] > 1.02:
                raise LimitError(
                    f"trajectory asks {self._names[j]} for {worst[j]:.2f} x its speed limit",
                    device=self.name,
                    joint=self._names[j],
                )
        self._trajectory = JointTrajectory(self._names, times - times[0], positions)
        self._goal = positions[-1].copy()
        self._t0 = self.world.now_s
        self._duration = self._trajectory.duration_s
        self._status = RUNNING
        self.world.mark("follow")

    def joint_positions(self) -> FloatArray:
        return frozen(self.q)

    def joint_velocities(self) -> FloatArray:
        return frozen(self.qd)

    def status(self) -> GoalStatus:
        return self._status

    def stop(self) -> None:
        self._goal = None
        self._trajectory = None
        self.qd = np.zeros(len(self._names))
        if self._status.running:
            self._status = IDLE

    # --- simulation ------------------------------------------------------------------
    def reference(self, t_s: float) -> FloatArray | None:
        """Where the joints should be at time ``t_s`` (None without a goal)."""
        if self._goal is None:
            return None
        s = (t_s - self._t0) / self._duration if self._duration > 0 else 1.0
        if self._trajectory is not None:
            sampled: FloatArray = self._trajectory.sample(t_s - self._t0)
            return sampled
        s = min(1.0, max(0.0, s))
        blend = s * s * (3.0 - 2.0 * s)
        out: FloatArray = self._start + blend * (self._goal - self._start)
        return out

    def proposal(self, t_s: float, dt_s: float) -> FloatArray:
        """The joint angles after ``dt_s`` toward the reference, within the speed limits."""
        ref = self.reference(t_s)
        if ref is None:
            current: FloatArray = self.q.copy()
            return current
        step = np.clip(ref - self.q, -self.speed_limits * dt_s, self.speed_limits * dt_s)
        out: FloatArray = self.q + step
        return out

    def commit(self, q: FloatArray, t_s: float, dt_s: float) -> None:
        """Accept the new joint angles at time ``t_s`` (after the world's contact check)."""
        self.qd = (q - self.q) / dt_s if dt_s > 0 else np.zeros_like(q)
        self.q = np.array(q)
        if self._goal is not None and self._status.running:
            ended = t_s >= self._t0 + self._duration - 1e-9
            if ended and np.all(np.abs(self.q - self._goal) < GOAL_TOLERANCE_RAD):
                self._status = DONE
                self._goal = None
                self._trajectory = None
                self.qd = np.zeros_like(q)

    def block(self, reason: str) -> None:
        """The world found the motion blocked: hold still and fail the goal."""
        self._goal = None
        self._trajectory = None
        self.qd = np.zeros(len(self._names))
        self._status = failed(reason)
