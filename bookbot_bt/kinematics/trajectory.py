"""Time-stamped joint trajectories, timed inside the joints' velocity limits.

`ArmTrajectory` has the fields of ``drivers.interfaces.JointTrajectory`` (``joint_names``,
``times_s`` (N,), ``positions`` (N, n)) without depending on the drivers, so a skill
converts one with ``JointTrajectory(t.joint_names, t.times_s, t.positions)``. Between
samples the motion is linear in joint space, so the largest speed of a joint is the
largest of its segment slopes, and `time_path` makes every slope at most the limit
times ``speed_scale``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bookbot_bt.kinematics.robot import FloatArray, frozen

#: No segment is shorter than this, so that a driver sees distinct samples.
MIN_SEGMENT_S = 0.02


@dataclass(frozen=True)
class ArmTrajectory:
    """Joint positions at strictly increasing times (from 0, relative to the start).

    Attributes:
        joint_names: the joints of each column of ``positions``.
        times_s: (N,) sample times in s, ``times_s[0] == 0``.
        positions: (N, len(joint_names)) joint positions in rad (or m), read-only.
    """

    joint_names: tuple[str, ...]
    times_s: FloatArray
    positions: FloatArray

    def __post_init__(self) -> None:
        times = frozen(self.times_s)
        positions = frozen(self.positions)
        if positions.ndim != 2 or positions.shape != (times.size, len(self.joint_names)):
            raise ValueError(
                f"positions must be ({times.size}, {len(self.joint_names)}), got {positions.shape}"
            )
        if times.size == 0 or np.any(np.diff(times) <= 0):
            raise ValueError("a trajectory needs strictly increasing times")
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "positions", positions)

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1] - self.times_s[0])

    @property
    def start(self) -> FloatArray:
        return frozen(self.positions[0])

    @property
    def end(self) -> FloatArray:
        return frozen(self.positions[-1])

    def sample(self, t_s: float) -> FloatArray:
        """Positions at ``t_s`` by linear interpolation, clamped to the ends."""
        return frozen(
            [
                np.interp(t_s, self.times_s, self.positions[:, j])
                for j in range(len(self.joint_names))
            ]
        )

    def max_speeds(self) -> FloatArray:
        """Largest speed of each joint over the trajectory (rad/s or m/s)."""
        if self.times_s.size < 2:
            return frozen(np.zeros(len(self.joint_names)))
        slopes = np.abs(np.diff(self.positions, axis=0)) / np.diff(self.times_s)[:, None]
        return frozen(slopes.max(axis=0))


def time_path(
    joint_names: Sequence[str],
    waypoints: Sequence[Sequence[float]] | Sequence[FloatArray] | FloatArray,
    velocity_limits: Sequence[float] | FloatArray,
    *,
    speed_scale: float = 0.8,
) -> ArmTrajectory:
    """Time a joint path so that no joint exceeds ``speed_scale`` times its limit.

    Repeated waypoints are dropped; a path of one waypoint gives a one-sample trajectory.
    """
    if not 0.0 < speed_scale <= 1.0:
        raise ValueError("speed_scale must be in (0, 1]")
    points = np.asarray(waypoints, dtype=np.float64)
    limits = np.asarray(velocity_limits, dtype=np.float64) * speed_scale
    if (
        points.ndim != 2
        or points.shape[1] != len(joint_names)
        or limits.shape != (len(joint_names),)
    ):
        raise ValueError("waypoints must be (M, n) and velocity_limits (n,)")
    kept = [points[0]]
    times = [0.0]
    for point in points[1:]:
        step = np.abs(point - kept[-1])
        if float(step.max()) < 1e-12:
            continue
        duration = max(float(np.max(step / limits)), MIN_SEGMENT_S)
        kept.append(point)
        times.append(times[-1] + duration)
    return ArmTrajectory(tuple(joint_names), np.array(times), np.array(kept))
