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
#: A smoothstep over distance D and time T peaks at this times D / T^2 in acceleration.
SMOOTHSTEP_ACCEL = 6.0
#: The joint controllers' time constant: velocity = reference's + error / this, s.
TRACKING_S = 0.1
#: The position error at which a servo gives its full torque (its P gain), rad.
FULL_LOAD_RAD = 0.02


class Waver:
    """The hand's slow wavering: per axis, two sines of seeded phase and period; and, with
    ``rotation_rad``, a rotation about the wrist made the same way from its own draws."""

    def __init__(
        self,
        rng: np.random.Generator,
        amplitude_m: float,
        period_s: float,
        rotation_rad: float = 0.0,
    ) -> None:
        self.amplitude_m = amplitude_m
        self.periods = period_s * rng.uniform(0.6, 1.6, size=(3, 2))
        self.phases = rng.uniform(0.0, 2.0 * math.pi, size=(3, 2))
        self.weights = rng.uniform(0.5, 1.0, size=(3, 2))
        self.weights /= self.weights.sum(axis=1, keepdims=True)
        self.rotation_rad = rotation_rad
        # drawn after the translation's, so that a seed's translation stays as it was
        self.rot_periods = period_s * rng.uniform(0.6, 1.6, size=(3, 2))
        self.rot_phases = rng.uniform(0.0, 2.0 * math.pi, size=(3, 2))

    def offset(self, t_s: float) -> FloatArray:
        """The hand's displacement (x, y, z) in the world at time ``t_s``, metres."""
        angles = 2.0 * math.pi * t_s / self.periods + self.phases
        out: FloatArray = self.amplitude_m * (self.weights * np.sin(angles)).sum(axis=1)
        return out

    def rotation(self, t_s: float) -> FloatArray:
        """The hand's rotation about the wrist at ``t_s``: a rotation vector (rad), world."""
        if self.rotation_rad == 0.0:
            return np.zeros(3)
        angles = 2.0 * math.pi * t_s / self.rot_periods + self.rot_phases
        out: FloatArray = self.rotation_rad * 0.5 * np.sin(angles).sum(axis=1)
        return out


class SimArm(Arm):
    """The arm of the simulated robot, stepped by the world."""

    def __init__(
        self, world: SimWorld, start: FloatArray, rng: np.random.Generator | None = None
    ) -> None:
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
        self.accel = float(world.settings.arm_accel)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.blocked_since: float | None = None
        self._load = np.zeros(len(self._names))  # the readings' lagging truth
        #: the servos' rated torques (the robot description's effort limits), N m
        self.effort_n_m = np.asarray(robot.model.effortLimit, dtype=np.float64)[indices]
        #: the torques the joints hold against the books pressing on the fingers, N m
        self.contact_n_m = np.zeros(len(self._names))
        self._pending_qd = np.zeros(len(self._names))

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
        distance = np.abs(goal - self.q)
        fastest = max(
            SMOOTHSTEP_PEAK * float(np.max(distance / self.speed_limits)),
            math.sqrt(SMOOTHSTEP_ACCEL * float(np.max(distance)) / self.accel),
        )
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

    def joint_loads(self) -> FloatArray:
        noise = self.world.settings.load_noise * self.rng.standard_normal(len(self._names))
        return frozen(np.clip(self._load + noise, -1.5, 1.5))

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
        """The joint angles after ``dt_s`` toward the reference, within the speed and
        acceleration limits: the controller tracks the reference's velocity plus its
        error, brakes in time for the goal, and changes speed by at most
        ``arm_accel * dt``, so a reference that asks for more lags behind."""
        ref = self.reference(t_s)
        if ref is None or dt_s <= 0:
            self._pending_qd = np.zeros(len(self._names))
            current: FloatArray = self.q.copy()
            return current
        before = self.reference(max(t_s - dt_s, self._t0))
        v_ref = (ref - before) / dt_s if before is not None else np.zeros_like(ref)
        v = v_ref + (ref - self.q) / TRACKING_S
        assert self._goal is not None
        to_goal = self._goal - self.q
        brake = np.sqrt(2.0 * self.accel * np.abs(to_goal))
        toward = np.sign(v) == np.sign(to_goal)
        v = np.where(toward, np.clip(v, -brake, brake), v)
        v = np.clip(v, -self.speed_limits, self.speed_limits)
        v = np.clip(v, self.qd - self.accel * dt_s, self.qd + self.accel * dt_s)
        self._pending_qd = v
        out: FloatArray = self.q + v * dt_s
        return out

    def commit(self, q: FloatArray, t_s: float, dt_s: float) -> None:
        """Accept the new joint angles at time ``t_s`` (after the world's contact check)."""
        self.qd = (q - self.q) / dt_s if dt_s > 0 else np.zeros_like(q)
        self.q = np.array(q)
        self.blocked_since = None
        self._track_load(t_s, dt_s)
        if self._goal is not None and self._status.running:
            ended = t_s >= self._t0 + self._duration - 1e-9
            close = np.all(np.abs(self.q - self._goal) < GOAL_TOLERANCE_RAD)
            if ended and close and np.all(np.abs(self.qd) < 0.05):
                self._status = DONE
                self._goal = None
                self._trajectory = None
                self.qd = np.zeros_like(q)

    def block(self, reason: str, t_s: float = 0.0, dt_s: float = 0.0) -> None:
        """The world found the step blocked: the joints hold, pressing, the goal runs on.

        The servos only notice through their load (the position error grows), until a
        block that lasts ``overload_s`` trips their overload error and fails the goal.
        """
        self.qd = np.zeros(len(self._names))
        if self.blocked_since is None:
            self.blocked_since = t_s
        self._track_load(t_s, dt_s)
        if t_s - self.blocked_since >= self.world.settings.overload_s - 1e-9:
            self._goal = None
            self._trajectory = None
            self.blocked_since = None
            self._status = failed(
                f"overload after {self.world.settings.overload_s:.2f} s pressing: {reason}"
            )

    def _track_load(self, t_s: float, dt_s: float) -> None:
        """The servos' loads, read through a lag: the torque from the position error, and
        the torque that holds the fingers against the books they push (``contact_n_m``,
        set by the world each step), over the servo's rated torque."""
        ref = self.reference(t_s)
        error = (ref - self.q) if ref is not None else np.zeros(len(self._names))
        pressing = self.contact_n_m / np.maximum(self.effort_n_m, 1e-9)
        true = np.clip(error / FULL_LOAD_RAD + pressing, -1.0, 1.0)
        lag = self.world.settings.load_delay_s
        k = 1.0 if lag <= 0 else min(1.0, dt_s / lag)
        self._load = self._load + k * (true - self._load)
