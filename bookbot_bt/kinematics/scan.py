"""The scan pose: the camera in front of a shelf, parallel to the shelf frame.

The camera frame C is put parallel to the shelf frame S (camera x = shelf x, docs/frames.md)
at ``distance_m`` in front of the spines and ``height_m`` above the board, so that the
laser line crosses the books at about ``height_m - D + distance_m tan L`` above the board.
By default the base stands in the aisle with its driving direction along the shelf (S's
-y, the shelf on its left), its centre ``BASE_STANDOFF_M`` in front of the board's edge
and level with the scanned place; the arm turns to the shelf (j1 = 90 deg) and its three
pitch joints (j2, j3, j5) set the camera's reach and height with the hand level, so one
base standoff serves every board from 0.4 m to 1.1 m and the base only drives along the
aisle. If the arm alone cannot reach, the base's x and y are freed (``move_base``); its
yaw is kept. The result carries the base goal and the arm's joints.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.collision import CollisionChecker
from bookbot_bt.kinematics.errors import NoIKSolution
from bookbot_bt.kinematics.robot import FloatArray, Robot
from bookbot_bt.kinematics.shelf import ShelfModel

#: Where the base stands by default: its centre this far in front of the board's edge...
BASE_STANDOFF_M = 0.88
#: ...and this far along the shelf (S's +y) from the scanned place.
BASE_LEAD_M = 0.0
#: The arm's posture that seeds the scan IK: turned to the shelf, hand level.
SCAN_SEED_ARM = (np.pi / 2, -0.6, 1.4, 0.0, -0.8, -np.pi / 2)


@dataclass(frozen=True)
class ScanPose:
    """A planned scan pose.

    Attributes:
        q: the full configuration (read-only).
        base: the base goal (x m, y m, yaw rad) in the world frame.
        arm: the six arm angles (read-only).
        T_world_camera: where the camera will be (pin.SE3).
        yaw_rad: the camera's yaw from the shelf frame's x (0: parallel to S).
    """

    q: FloatArray
    base: tuple[float, float, float]
    arm: FloatArray
    T_world_camera: Any
    yaw_rad: float = 0.0


def scan_camera_pose(
    T_world_shelf: Any, *, y_m: float = 0.0, distance_m: float = 0.25, height_m: float = 0.12
) -> Any:
    """The camera pose (pin.SE3): parallel to S, ``distance_m`` in front of the spines.

    Args:
        T_world_shelf: the shelf frame S of the board (docs/frames.md).
        y_m: the camera's place along the shelf (S's y).
        distance_m: from the spines (at S's x = 0) to the camera.
        height_m: of the camera above the board's top surface.
    """
    return pin.SE3(T_world_shelf) * pin.SE3(np.eye(3), np.array([-distance_m, y_m, height_m]))


def default_base(
    T_world_shelf: Any,
    y_m: float,
    *,
    standoff_m: float = BASE_STANDOFF_M,
    lead_m: float = BASE_LEAD_M,
) -> tuple[float, float, float]:
    """A base pose in the aisle driving along the shelf (S's -y), the shelf on its left.

    Its centre is ``standoff_m`` in front of the board's edge and ``lead_m`` along S's +y
    from ``y_m``.
    """
    T = pin.SE3(T_world_shelf)
    point = T.act(np.array([-standoff_m, y_m + lead_m, 0.0]))
    heading = T.rotation @ np.array([0.0, -1.0, 0.0])
    return float(point[0]), float(point[1]), float(np.arctan2(heading[1], heading[0]))


def plan_scan_pose(
    robot: Robot,
    T_world_shelf: Any,
    *,
    y_m: float = 0.0,
    distance_m: float = 0.25,
    height_m: float = 0.12,
    base: Sequence[float] | None = None,
    move_base: bool = True,
    q_now: FloatArray | None = None,
    shelf: ShelfModel | None = None,
    max_yaw_rad: float = 0.0,
) -> ScanPose:
    """Plan the scan pose in front of a board.

    Args:
        robot: the model.
        T_world_shelf: the board's shelf frame S.
        y_m, distance_m, height_m: see `scan_camera_pose`.
        base: where the base stands (x, y, yaw); default: `default_base`. With
            ``move_base`` its x and y move when the arm alone cannot reach; yaw is kept.
        move_base: False keeps the base where it is (the arm alone may not reach).
        q_now: the present configuration (its gripper opening is kept), or None.
        shelf: obstacles to check the pose against (None: no check).
        max_yaw_rad: with the base held, a camera beside the base's line cannot stay
            parallel to S (the arm has no wrist yaw); up to this yaw about the vertical it
            may turn to face along the line from the shoulder instead (``ScanPose.yaw_rad``
            says how much). 0 keeps it parallel.

    Raises:
        NoIKSolution: the pose cannot be reached.
        CollisionError: the pose hits an obstacle of ``shelf``.
    """
    target = scan_camera_pose(T_world_shelf, y_m=y_m, distance_m=distance_m, height_m=height_m)
    if base is None:
        base_pose = default_base(T_world_shelf, y_m)
    else:
        base_pose = (float(base[0]), float(base[1]), float(base[2]))
    start = np.array(robot.configuration(base_pose, SCAN_SEED_ARM))
    if q_now is not None:
        start[list(robot.finger_indices)] = np.asarray(q_now)[list(robot.finger_indices)]
    held = ["j6", *robot.finger_joint_names]
    yaw = 0.0
    try:
        q = robot.ik(target, "camera", q0=start, fixed=[*held, *robot.base_joint_names])
    except NoIKSolution as error:
        if move_base:
            q = robot.ik(target, "camera", q0=start, fixed=[*held, "base_yaw"])
        else:
            yaw = _facing_yaw(robot, start, target, T_world_shelf)
            if abs(yaw) > max_yaw_rad or abs(yaw) < 1e-6:
                raise error
            turned = pin.SE3(target.rotation @ _rot_z(yaw), target.translation)
            q = robot.ik(turned, "camera", q0=start, fixed=[*held, *robot.base_joint_names])
    if shelf is not None:
        CollisionChecker(robot, shelf).check_path([q], phase="scan")
    state = robot.split(q)
    return ScanPose(q, state.base, state.arm, robot.fk(q, "camera"), yaw)


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _facing_yaw(robot: Robot, q: np.ndarray, target: Any, T_world_shelf: Any) -> float:
    """The camera's yaw from S's x that faces along the line from the shoulder.

    Without a wrist yaw, the shoulder, the wrist and the camera of a level hand line up
    seen from above, so that yaw makes the level pose reachable with the base held.
    """
    shoulder = robot.fk(q, "link2").translation
    d = np.asarray(target.translation) - shoulder
    x_axis = pin.SE3(T_world_shelf).rotation[:, 0]
    heading = np.arctan2(d[1], d[0]) - np.arctan2(x_axis[1], x_axis[0])
    return float(np.arctan2(np.sin(heading), np.cos(heading)))
