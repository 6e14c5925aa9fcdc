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
    target = np.array([spine_x_m, y_m, stripe_height_m, distance_m])
    laser = (float(robot.laser_baseline_m), float(robot.laser_tilt_rad))
    found: list[tuple[float, FloatArray]] = []
    problems = []
    aim = T_world_shelf @ np.array([spine_x_m - distance_m, y_m, stripe_height_m, 1.0])
    base = [float(q_start[robot.index(name)]) for name in robot.base_joint_names]
    bearing = math.atan2(aim[1] - base[1], aim[0] - base[0]) - base[2]
    bearing = math.atan2(math.sin(bearing), math.cos(bearing))
    for seed in _seeds(q_start, indices, bearing):
        try:
            q = _solve(robot, seed, indices, T_world_shelf, target, laser, iterations)
        except NoScanPose as error:
            problems.append(str(error))
            continue
        R = np.linalg.inv(T_world_shelf)[:3, :3] @ np.asarray(robot.fk(q, "camera").rotation)
        pitch = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
        found.append((abs(pitch), q))
    if not found:
        raise NoScanPose(f"no scan pose at shelf y {y_m * 1e3:+.0f} mm ({problems[0]})")
    pitch, q = min(found, key=lambda item: item[0])
    if pitch > MAX_PITCH:
        raise NoScanPose(
            f"the scan view at shelf y {y_m * 1e3:+.0f} mm needs a pitch of"
            f" {math.degrees(pitch):.0f} deg"
        )
    return q


#: Starting postures of joints 1 to 5 (elbow up and down, folded and stretched).
SEEDS = (
    (0.0, -0.3, 0.6, 0.0, 0.0),
    (0.0, -0.8, 1.6, 0.0, 0.0),
    (0.0, 0.3, -0.6, 0.0, 0.0),
    (0.0, -1.2, 2.2, 0.0, 0.0),
    (0.0, 0.6, 0.3, 0.0, 0.0),
)


def _seeds(q_start: FloatArray, indices: list[int], bearing: float) -> list[FloatArray]:
    """The present posture, then each of `SEEDS` turned toward the view (j1 = bearing,
    j4 = -bearing keeps the camera facing the shelf)."""
    out = [np.array(q_start, dtype=np.float64)]
    for values in SEEDS:
        q = np.array(q_start, dtype=np.float64)
        q[indices] = values
        q[indices[0]] = bearing
        q[indices[3]] = -bearing
        out.append(q)
    return out


def _solve(
    robot: Any,
    q_start: FloatArray,
    indices: list[int],
    T_world_shelf: FloatArray,
    target: FloatArray,
    laser: tuple[float, float],
    iterations: int,
) -> FloatArray:
    lower = np.asarray(robot.lower_limits)[indices]
    upper = np.asarray(robot.upper_limits)[indices]
    q = np.array(q_start, dtype=np.float64)
    q[indices] = np.clip(q[indices], lower, upper)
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
        raise NoScanPose(f"best error {error:.4f}")
    return q
