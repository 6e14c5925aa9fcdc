"""The line follower and the odometry, closed loop on an ideal differential base (pure)."""

from __future__ import annotations

import math
import random

import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.line_follower import LineFollower
from bookbot_bt.drivers.odometry import DiffDriveOdometry, wrap_angle


def integrate(pose: Pose2D, speed: float, turn: float, dt: float) -> Pose2D:
    heading = pose.yaw + 0.5 * turn * dt
    return Pose2D(
        pose.x + speed * dt * math.cos(heading),
        pose.y + speed * dt * math.sin(heading),
        wrap_angle(pose.yaw + turn * dt),
    )


@pytest.mark.parametrize("rate_hz", [20.0, 50.0])
def test_random_goals_are_reached_within_tolerance_never_above_speed(rate_hz: float) -> None:
    rng = random.Random(int(rate_hz))
    for _ in range(20):
        start = Pose2D(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-math.pi, math.pi))
        corners = [Pose2D(rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0) for _ in range(2)]
        goal = Pose2D(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi))
        follower = LineFollower(start, [*corners, goal], speed_mps=0.3, tolerance_m=0.01)
        pose, dt, elapsed = start, 1.0 / rate_hz, 0.0
        top = 0.0
        while not follower.done and elapsed < 120.0:
            speed, turn = follower.command(pose)
            top = max(top, abs(speed))
            pose = integrate(pose, speed, turn, dt)
            elapsed += dt
        assert follower.done, (start, corners, goal)
        assert pose.distance_to(goal) <= 0.0101
        assert abs(wrap_angle(pose.yaw - goal.yaw)) <= 0.021
        assert top <= 0.3 + 1e-9
        assert elapsed < follower.length_m / 0.3 + 30.0


def test_odometry_straight_turn_and_circle() -> None:
    odometry = DiffDriveOdometry(0.05, 0.4, Pose2D(0.0, 0.0, 0.0))
    odometry.update(0.0, 0.0)
    turn = 1.0 / (2 * math.pi * 0.05)  # wheel turns per metre
    pose = odometry.update(turn, turn)
    assert (pose.x, pose.y, pose.yaw) == pytest.approx((1.0, 0.0, 0.0))
    quarter = (math.pi / 2) * 0.2 * turn  # each wheel's arc for a quarter turn on the spot
    pose = odometry.update(turn - quarter, turn + quarter)
    assert (pose.x, pose.y, pose.yaw) == pytest.approx((1.0, 0.0, math.pi / 2))
    odometry.reset(Pose2D(0.0, 0.0, 0.0))
    left = right = 0.0
    odometry.update(left, right)
    radius = 1.0
    for _ in range(400):  # a full circle of radius 1 m in small steps
        left += (2 * math.pi * (radius - 0.2)) / 400 * turn
        right += (2 * math.pi * (radius + 0.2)) / 400 * turn
        pose = odometry.update(left, right)
    assert (pose.x, pose.y) == pytest.approx((0.0, 0.0), abs=1e-6)
    assert odometry.body_speeds(*odometry.wheel_speeds(0.2, 0.5)) == pytest.approx((0.2, 0.5))
