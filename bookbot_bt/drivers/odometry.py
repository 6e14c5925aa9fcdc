"""Differential-drive odometry from the two wheels' positions (pure).

Each update takes the wheels' total travel in turns (signed so that positive drives the
base forward) and integrates the pose with the midpoint rule: the base moved
``(dl + dr) / 2`` along its heading halfway through the turn ``(dr - dl) / track_m``.
"""

from __future__ import annotations

import math

from bookbot_bt.drivers.interfaces import Pose2D


def wrap_angle(angle_rad: float) -> float:
    """``angle_rad`` in [-π, π)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


class DiffDriveOdometry:
    """The pose of a two-wheeled base, integrated from wheel turns."""

    def __init__(self, wheel_radius_m: float, track_m: float, pose: Pose2D) -> None:
        self.wheel_radius_m = wheel_radius_m
        self.track_m = track_m
        self.pose = pose
        self._last: tuple[float, float] | None = None

    def reset(self, pose: Pose2D) -> None:
        """Start again from ``pose`` (the next update only records the wheels)."""
        self.pose = pose
        self._last = None

    def update(self, left_turns: float, right_turns: float) -> Pose2D:
        """Advance with the wheels' present positions; returns the new pose."""
        if self._last is None:
            self._last = (left_turns, right_turns)
            return self.pose
        circumference = 2.0 * math.pi * self.wheel_radius_m
        left_m = (left_turns - self._last[0]) * circumference
        right_m = (right_turns - self._last[1]) * circumference
        self._last = (left_turns, right_turns)
        forward = 0.5 * (left_m + right_m)
        turn = (right_m - left_m) / self.track_m
        heading = self.pose.yaw + 0.5 * turn
        self.pose = Pose2D(
            self.pose.x + forward * math.cos(heading),
            self.pose.y + forward * math.sin(heading),
            wrap_angle(self.pose.yaw + turn),
        )
        return self.pose

    def wheel_speeds(self, speed_mps: float, turn_radps: float) -> tuple[float, float]:
        """Left and right wheel speeds in turns/s for a body speed and turn rate."""
        circumference = 2.0 * math.pi * self.wheel_radius_m
        half = 0.5 * turn_radps * self.track_m
        return (speed_mps - half) / circumference, (speed_mps + half) / circumference

    def body_speeds(self, left_turns_s: float, right_turns_s: float) -> tuple[float, float]:
        """Forward speed (m/s) and turn rate (rad/s) for wheel speeds in turns/s."""
        circumference = 2.0 * math.pi * self.wheel_radius_m
        left, right = left_turns_s * circumference, right_turns_s * circumference
        return 0.5 * (left + right), (right - left) / self.track_m
