"""Timing joint paths inside the velocity limits."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.kinematics import ArmTrajectory, time_path


def test_time_path_respects_scaled_limits() -> None:
    rng = np.random.default_rng(5)
    limits = np.array([1.0, 0.8, 1.0, 2.0, 1.5, 2.0])
    waypoints = np.cumsum(rng.normal(0, 0.3, (30, 6)), axis=0)
    trajectory = time_path(tuple(f"j{i}" for i in range(1, 7)), waypoints, limits, speed_scale=0.5)
    assert np.all(trajectory.max_speeds() <= 0.5 * limits + 1e-12)
    # Some joint runs at the limit in every segment (no time wasted).
    slopes = np.abs(np.diff(trajectory.positions, axis=0)) / np.diff(trajectory.times_s)[:, None]
    assert np.allclose((slopes / (0.5 * limits)).max(axis=1), 1.0)
    assert trajectory.sample(0.0) == pytest.approx(waypoints[0])
    assert trajectory.sample(trajectory.duration_s) == pytest.approx(waypoints[-1])
    assert not trajectory.positions.flags.writeable


def test_repeated_waypoints_are_dropped() -> None:
    trajectory = time_path(("a",), [[0.0], [0.0], [1.0]], [1.0], speed_scale=1.0)
    assert trajectory.times_s.tolist() == [0.0, 1.0]


def test_bad_trajectories_are_refused() -> None:
    with pytest.raises(ValueError, match="increasing"):
        ArmTrajectory(("a",), np.array([0.0, 0.0]), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="positions must be"):
        ArmTrajectory(("a", "b"), np.array([0.0, 1.0]), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="speed_scale"):
        time_path(("a",), [[0.0], [1.0]], [1.0], speed_scale=1.5)
