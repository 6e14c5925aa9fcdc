"""From a book pose-feature (SENSOR.md, camera frame) to the book in the world.

The feature gives, at the laser line, the spine's edges ``y_left`` > ``y_right``, its depth
``spine_x``, the ``lean`` (rad, positive when the top is further toward +y) and the
``thickness``. Any object with those attributes will do (the perception package's
``BookPose``, a test's stand-in). The laser line's height on the spine follows from the
laser plane ``z = -D + x tan L`` in the camera frame (D, L from the robot description).

The book frame B: origin on the spine face, mid-thickness, at the laser line; x into the
shelf (the shelf's x), y the normal of the book's sides (toward +y of the shelf when
upright), z along the book's height (leaning with it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.errors import PlanningError
from bookbot_bt.kinematics.robot import Robot
from bookbot_bt.kinematics.shelf import Box

#: Assumed size of a book the feature does not measure: its depth (spine to fore-edge)
#: and its height (A5 is 0.21 m tall, A4 0.297 m).
BOOK_DEPTH_M = 0.2
BOOK_HEIGHT_M = 0.24


class BookFeature(Protocol):
    """What the planner reads of a book pose-feature (SENSOR.md)."""

    @property
    def y_left(self) -> float: ...
    @property
    def y_right(self) -> float: ...
    @property
    def spine_x(self) -> float: ...
    @property
    def lean(self) -> float: ...
    @property
    def thickness(self) -> float: ...


@dataclass(frozen=True)
class BookTarget:
    """A book located in the world.

    Attributes:
        T_world_book: the book frame B (see the module docstring), pin.SE3.
        lean_rad: the lean about the shelf's x axis (shelf frame, SENSOR.md sign).
        thickness_m: the book's own thickness.
        height_above_board_m: the laser line's height on the spine above the board.
    """

    T_world_book: Any
    lean_rad: float
    thickness_m: float
    height_above_board_m: float


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def book_target(
    robot: Robot, book: BookFeature, T_world_camera: Any, T_world_shelf: Any
) -> BookTarget:
    """Locate a book from its pose-feature and the camera pose of the frame it came from."""
    thickness = float(book.thickness)
    if not (np.isfinite(thickness) and thickness > 0):
        raise PlanningError(f"book thickness {thickness!r} is not a positive length")
    x = float(book.spine_x)
    if not (np.isfinite(x) and x > 0):
        raise PlanningError(f"spine depth {x!r} is not a positive distance in front of the camera")
    D, L = robot.laser_baseline_m, robot.laser_tilt_rad
    centre_camera = np.array([x, 0.5 * (book.y_left + book.y_right), -D + x * np.tan(L)])
    up_camera = np.array([0.0, np.sin(book.lean), np.cos(book.lean)])
    T_wc = pin.SE3(T_world_camera)
    T_ws = pin.SE3(T_world_shelf)
    up_shelf = T_ws.rotation.T @ (T_wc.rotation @ up_camera)
    lean = float(np.arctan2(up_shelf[1], up_shelf[2]))
    centre_shelf = T_ws.actInv(T_wc.act(centre_camera))
    # B's axes in S: x = S's x, z = the book's up (leaning toward +y), y = z cross x.
    R_sb = _rot_x(-lean)
    T_world_book = T_ws * pin.SE3(R_sb, centre_shelf)
    return BookTarget(T_world_book, lean, thickness, float(centre_shelf[2]))


def at_height(target: BookTarget, height_m: float) -> BookTarget:
    """The same book with its frame's origin moved along its mid-line to ``height_m``.

    ``height_m`` is above the board; the origin slides along the book's leaning up axis.
    """
    cos_lean = max(float(np.cos(target.lean_rad)), 1e-3)
    along_up = (height_m - target.height_above_board_m) / cos_lean
    T = target.T_world_book * pin.SE3(np.eye(3), np.array([0.0, 0.0, along_up]))
    return BookTarget(T, target.lean_rad, target.thickness_m, float(height_m))


def book_box(
    target: BookTarget,
    name: str,
    *,
    depth_m: float = BOOK_DEPTH_M,
    height_m: float = BOOK_HEIGHT_M,
) -> Box:
    """The box of a book standing on the board (bottom edge at the board's surface)."""
    cos_lean = max(np.cos(target.lean_rad), 1e-3)
    # Along the book's up axis, from the laser point down to the board, then up to mid-height.
    along_up = height_m / 2 - target.height_above_board_m / cos_lean
    centre = np.array([depth_m / 2, 0.0, along_up])
    T = target.T_world_book * pin.SE3(np.eye(3), centre)
    return Box(name, np.array([depth_m, target.thickness_m, height_m]), T)


def feature_box(
    robot: Robot,
    book: BookFeature,
    T_world_camera: Any,
    T_world_shelf: Any,
    name: str,
    *,
    depth_m: float = BOOK_DEPTH_M,
    height_m: float = BOOK_HEIGHT_M,
) -> Box:
    """The box of a book from its pose-feature (for the neighbours of a target book)."""
    target = book_target(robot, book, T_world_camera, T_world_shelf)
    return book_box(target, name, depth_m=depth_m, height_m=height_m)
