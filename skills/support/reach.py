"""Posing the hand camera for a scan when the base stays where it is.

The camera sits on the hand before the swing joint, so joints 1 to 5 place it. With the
base fixed they cannot give it an arbitrary pose: this solver asks only for what a scan
needs (SENSOR.md, docs/frames.md): the camera at a chosen distance in front of the spines
and at a chosen place along the shelf, looking into the shelf without yaw or roll, and its
pitch free, with the laser stripe then crossing the spines at a chosen height above the
board. Damped least squares on those five conditions over joints 1 to 5.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from drivers.interfaces import FloatArray

#: Convergence on the conditions (m, and unit-vector components).
TOLERANCE = 1e-6

#: The steepest pitch accepted for a scan view (rad): perception expects a camera roughly
#: perpendicular to the spines.
MAX_PITCH = math.radians(35.0)


class NoScanPose(Exception):
    """No pose of joints 1 to 5 gives the view; raised as a planning failure by callers."""


def _residual(
    robot: Any,
    q: FloatArray,
    T_world_shelf: FloatArray,
    target: FloatArray,
    laser: tuple[float, float],
) -> FloatArray:
    """Conditions of the view, all zero when met (shelf-frame quantities)."""
    pose = robot.fk(q, "camera")
    T_shelf = np.linalg.inv(T_world_shelf)
    p = T_shelf[:3, :3] @ np.asarray(pose.translation) + T_shelf[:3, 3]
    R = T_shelf[:3, :3] @ np.asarray(pose.rotation)
    forward, left = R[:, 0], R[:, 1]
    pitch = math.asin(max(-1.0, min(1.0, -float(forward[2]))))
    # The stripe lies D below the axis at the projector, rising by tan(L) per metre.
    baseline_m, tilt = laser
    depth_m = float(target[0] - p[0]) / max(math.cos(pitch), 1e-6)
    stripe_drop_m = baseline_m - depth_m * math.tan(tilt)
    height = float(p[2]) - depth_m * math.sin(pitch) - stripe_drop_m * math.cos(pitch)
    return np.array(
        [
            float(p[0]) - (float(target[0]) - float(target[3])),
            float(p[1]) - float(target[1]),
            height - float(target[2]),
            float(forward[1]),
            float(left[2]),
        ]
    )


def scan_configuration(
    robot: Any,
    q_start: FloatArray,
    T_world_shelf: FloatArray,
    *,
    y_m: float,
    spine_x_m: float,
    distance_m: float,
    stripe_height_m: float,
    iterations: int = 60,
) -> FloatArray:
    """The model's q (base and swing joint as in ``q_start``) for a scan view.

    Args:
        robot: the kinematic model (`bookbot_bt.kinematics.Robot`).
        q_start: where to start; the base, j6 and the fingers keep their values.
        T_world_shelf: the board's shelf frame.
        y_m: the view's place along the shelf (S's y).
        spine_x_m: S's x of the spine faces.
        distance_m: horizontal distance from the camera to the spines.
        stripe_height_m: where the stripe should cross the spines, above the board.

    Raises:
        NoScanPose: no solution within the limits and the pitch bound.
    """
    indices = [robot.index(name) for name in ("j1", "j2", "j3", "j4", "j5")]
    lower = np.asarray(robot.lower_limits)[indices]
    upper = np.asarray(robot.upper_limits)[indices]
    target = np.array([spine_x_m, y_m, stripe_height_m, distance_m])
    laser = (float(robot.laser_baseline_m), float(robot.laser_tilt_rad))
    q = np.array(q_start, dtype=np.float64)
    best: tuple[float, FloatArray] = (math.inf, q.copy())
    for _ in range(iterations):
        r = _residual(robot, q, T_world_shelf, target, laser)
        error = float(np.max(np.abs(r)))
        if error < best[0]:
            best = (error, q.copy())
        if error < TOLERANCE:
            break
        J = np.zeros((5, 5))
        for k, index in enumerate(indices):
            dq = np.array(q)
            dq[index] += 1e-6
            J[:, k] = (_residual(robot, dq, T_world_shelf, target, laser) - r) / 1e-6
        step = np.linalg.solve(J.T @ J + 1e-6 * np.eye(5), -J.T @ r)
        scale = min(1.0, 0.5 / max(float(np.max(np.abs(step))), 1e-12))
        q[indices] = np.clip(q[indices] + scale * step, lower, upper)
    error, q = best
    if error > 1e-4:
        raise NoScanPose(f"no scan pose at shelf y {y_m * 1e3:+.0f} mm (best error {error:.4f})")
    R = np.linalg.inv(T_world_shelf)[:3, :3] @ np.asarray(robot.fk(q, "camera").rotation)
    pitch = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    if abs(pitch) > MAX_PITCH:
        raise NoScanPose(
            f"the scan view at shelf y {y_m * 1e3:+.0f} mm needs a pitch of"
            f" {math.degrees(pitch):.0f} deg"
        )
    out: FloatArray = q
    return out
