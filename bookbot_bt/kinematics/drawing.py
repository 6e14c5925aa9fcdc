"""A picture of the robot in a pose: its collision boxes and key frames, drawn with OpenCV."""

from __future__ import annotations

from collections.abc import Sequence
from itertools import product

import cv2
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from bookbot_bt.kinematics.robot import FloatArray, Robot
from bookbot_bt.kinematics.shelf import Box

#: Viewing directions: the picture's right and up axes in the world frame.
VIEWS = {
    "side": (np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])),
    "front": (np.array([0.0, -1.0, 0.0]), np.array([0.0, 0.0, 1.0])),
    "top": (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])),
    "oblique": (np.array([0.8, -0.6, 0.0]), np.array([-0.21, -0.28, 0.94])),
}
_EDGES = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]


def _corners(size: np.ndarray, pose: pin.SE3) -> np.ndarray:
    signs = np.array(list(product((-0.5, 0.5), repeat=3)))
    corners: np.ndarray = (pose.rotation @ (signs * size).T).T + pose.translation
    return corners


def draw(
    robot: Robot,
    q: FloatArray,
    *,
    view: str = "oblique",
    size_px: int = 640,
    obstacles: Sequence[Box] = (),
) -> npt.NDArray[np.uint8]:
    """A BGR picture (size_px x size_px) of the robot at ``q`` seen from ``view``."""
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r}; views: {', '.join(VIEWS)}")
    right, up = VIEWS[view]
    model, data = robot.model, robot.data
    pin.framesForwardKinematics(model, data, np.asarray(q))
    geometry_data = robot.collision_model.createData()
    pin.updateGeometryPlacements(model, data, robot.collision_model, geometry_data)
    bodies = []
    for k, geometry in enumerate(robot.collision_model.geometryObjects):
        size = 2 * np.asarray(geometry.geometry.halfSide)
        bodies.append((_corners(size, geometry_data.oMg[k]), (60, 60, 60)))
    for box in obstacles:
        bodies.append((_corners(np.asarray(box.size_m), box.T_world_box), (40, 120, 200)))
    points = np.vstack([c for c, _ in bodies] + [np.zeros((1, 3))])
    flat = np.stack([points @ right, points @ up], axis=1)
    low, high = flat.min(axis=0), flat.max(axis=0)
    scale = 0.9 * size_px / float(np.max(high - low))
    centre = 0.5 * (low + high)

    def pixel(p: np.ndarray) -> tuple[int, int]:
        u = (float(p @ right) - centre[0]) * scale + size_px / 2
        v = size_px / 2 - (float(p @ up) - centre[1]) * scale
        return round(u), round(v)

    image = np.full((size_px, size_px, 3), 255, dtype=np.uint8)
    floor_a, floor_b = pixel(np.array([-3.0, -3.0, 0.0])), pixel(np.array([3.0, 3.0, 0.0]))
    if view in ("side", "front"):
        cv2.line(image, (0, floor_a[1]), (size_px - 1, floor_b[1]), (180, 180, 180), 1)
    for corners, colour in bodies:
        for a, b in _EDGES:
            cv2.line(image, pixel(corners[a]), pixel(corners[b]), colour, 1, cv2.LINE_AA)
    axis_m = 0.08
    for name in ("hand", "camera", "laser", "gripper"):
        frame = data.oMf[robot.frame_id(name)]
        origin = pixel(frame.translation)
        for axis, colour in zip(range(3), ((0, 0, 230), (0, 170, 0), (230, 0, 0)), strict=True):
            tip = pixel(frame.translation + axis_m * frame.rotation[:, axis])
            cv2.line(image, origin, tip, colour, 2, cv2.LINE_AA)
        cv2.putText(
            image,
            name,
            (origin[0] + 4, origin[1] - 4),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.35,
            (0, 0, 0),
            1,
            cv2.LINE_AA,
        )
    return image
