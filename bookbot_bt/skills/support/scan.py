"""Taking one view of a shelf: scan pose, laser on and off frames, books located.

Shared by `scan_shelf` (several views, merged) and `verify_taken` (one more look where
the book stood). The frames pass to `bookbot_bt.perception.locate_books`; the books come
back in the camera frame and are put in the board's shelf frame with the camera's pose.
"""

from __future__ import annotations

import math
from collections.abc import Generator
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, Frame
from bookbot_bt.skills.support.arm import ArmSkill
from bookbot_bt.skills.support.books import ShelfBook, View, to_shelf
from bookbot_bt.skills.support.context import library_map, sensor_model
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.work import await_frame, offload

#: Clock time a look's perception (one frame pair) is charged under the simulation (s):
#: the order of its measured cost on one core (docs/skills.md, Long work off the tick).
PERCEPTION_CHARGE_S = 0.15

#: A scan pose farther than this from the arm (on some joint, rad) is reached through a
#: pose ``STAND_OFF_M`` farther out from the shelf.
FAR_RAD = 0.35
STAND_OFF_M = 0.12

#: Speed of the base's short moves along the aisle (m/s).
BASE_SPEED_MPS = 0.2

#: Clock time planning a scan pose is charged (s).
SCAN_POSE_CHARGE_S = 0.05

#: A book whose edge lies within this of the image's side may be cut by it (px): the
#: stripe fades in the corners, so an end there is no proof of the book's edge.
BORDER_MARGIN_PX = 6.0

if TYPE_CHECKING:
    import numpy.typing as npt

    from bookbot_bt.perception.pose import BookPose


def locate(
    laser_image: npt.NDArray[np.uint8], scene_image: npt.NDArray[np.uint8], sensor: Any
) -> list[BookPose]:
    """The books of a frame pair (perception's `locate_books`, laser-on frame first)."""
    import importlib

    # Looked up by name: perception's package may not export it yet while it is written.
    perception = importlib.import_module("bookbot_bt.perception")
    return list(perception.locate_books(laser_image, sensor, scene_image=scene_image))


def shelf_books(laser: Frame, scene: Frame, view: View, sensor: Any) -> tuple[ShelfBook, ...]:
    """The books of a frame pair in the shelf frame (the work a look hands to the worker)."""
    poses = locate(laser.image, scene.image, sensor)
    normal = tuple(float(v) for v in sensor.laser_normal)
    return tuple(to_shelf(pose, view, normal, float(sensor.laser_offset_m)) for pose in poses)


def near_border(pose: BookPose, width_px: float, margin_px: float = BORDER_MARGIN_PX) -> bool:
    """Whether a book's edge at the stripe lies within ``margin_px`` of the image's left or
    right side (rectified columns): whether it ends there or is cut cannot be told."""
    left, right = float(pose.col_left), float(pose.col_right)
    if not (math.isfinite(left) and math.isfinite(right)):
        return False
    return min(left, right) < margin_px or max(left, right) > width_px - 1.0 - margin_px


def cut_at_border(
    books: tuple[ShelfBook, ...], width_px: float, margin_px: float = BORDER_MARGIN_PX
) -> tuple[ShelfBook, ...]:
    """``books`` of one view with those whose edge lies at the image's side taken as cut
    by it (`near_border`): partial, never a whole book of the survey (another view, where
    the book stands farther in, sees it whole)."""
    out = []
    for book in books:
        if not book.partial and near_border(book.pose, width_px, margin_px):
            book = replace(book, partial=True, pose=replace(book.pose, partial=True))
        out.append(book)
    return tuple(out)


@dataclass(frozen=True, eq=False)
class Shot:
    """One view's result: where the camera was and the books it found (shelf frame)."""

    view: View
    books: tuple[ShelfBook, ...]
    laser: Frame
    scene: Frame


class ScanningSkill(ArmSkill):
    """An arm skill that can look at a shelf (`look`)."""

    def shelf_transform(self, shelf: str, board: int) -> FloatArray:
        """T_world_shelf of a board of a shelf in the map."""
        T: FloatArray = library_map(self.config).T_world_shelf(shelf, board)
        return T

    def base_shelf_y_m(self, shelf: str) -> float:
        """Where the base stands along the shelf (S's y of the base's centre)."""
        base = self.base_pose()
        return float(library_map(self.config).shelf(shelf).to_shelf(base.x, base.y)[1])

    def stand_before(self, shelf: str, y_m: float, reach_m: float) -> Steps:
        """Drive the base along the aisle to stand in front of shelf y ``y_m`` (same
        distance from the shelf) unless it already stands within ``reach_m`` of it."""
        library = library_map(self.config)
        base = self.base_pose()
        x_m, y_now = library.shelf(shelf).to_shelf(base.x, base.y)
        if abs(y_now - y_m) <= reach_m:
            return
        goal = library.stand_pose(shelf, y_m=y_m, distance_m=-x_m)
        mover = self.drivers.base
        yield from self.await_goal(
            mover,
            lambda: mover.move_to(goal, speed_mps=BASE_SPEED_MPS, tolerance_m=0.005),
            f"moving along the shelf to y {y_m * 1e3:+.0f} mm",
        )

    def capture(self, laser_on: bool, settle_s: float) -> Generator[None, None, Frame]:
        """Switch the laser, wait ``settle_s``, and take a frame exposed after the switch
        (asked of the camera and polled: the tick never waits for it)."""
        self.drivers.laser.set(laser_on)
        switched_s = self.clock.now()
        yield from self.wait_s(settle_s)
        frame: Frame = yield from await_frame(self, self.drivers.camera)
        if frame.laser_on != laser_on or frame.stamp_s < switched_s - 1e-9:
            yield from self.wait_s(settle_s)
            frame = yield from await_frame(self, self.drivers.camera)
            if frame.laser_on != laser_on:
                state = "on" if laser_on else "off"
                raise SkillFailed(f"the camera gives no frame with the laser {state}")
        return frame

    def look_again(self, y_m: float) -> Generator[None, None, Shot]:
        """Look at shelf y ``y_m`` of the shelf and board scanned (``/shelf/id``,
        ``/shelf/board``), from the skill's ``distance_m`` with its ``settle_s``."""
        shelf, board = self.read("/shelf/id"), self.read("/shelf/board")
        if shelf is None or board is None:
            raise SkillFailed("no scanned shelf on the blackboard (scan_shelf first)")
        shot = yield from self.look(
            str(shelf),
            int(board),
            y_m,
            float(self.params["distance_m"]),
            float(self.params["settle_s"]),
        )
        return shot

    def look(
        self, shelf: str, board: int, y_m: float, distance_m: float, settle_s: float
    ) -> Generator[None, None, Shot]:
        """Move the camera in front of shelf y ``y_m`` and find the books there."""
        T_world_shelf = self.shelf_transform(shelf, board)
        planner = self.planner()
        q = yield from offload(
            self,
            "planning",
            SCAN_POSE_CHARGE_S,
            planner.scan_pose,
            T_world_shelf,
            y_m,
            distance_m,
            self.base_pose(),
            self.q_arm(),
        )
        if float(np.max(np.abs(np.asarray(q) - self.q_arm()))) > FAR_RAD:
            # From far (tucked, or after a grasp) come in from a pose farther out, so that
            # the joint-space move cannot sweep the fingers through the row's front.
            q_out = yield from offload(
                self,
                "planning",
                SCAN_POSE_CHARGE_S,
                planner.scan_pose,
                T_world_shelf,
                y_m,
                distance_m + STAND_OFF_M,
                self.base_pose(),
                self.q_arm(),
            )
            yield from self.move_arm(q_out, f"clear of the shelf at y {y_m * 1e3:+.0f} mm")
        yield from self.move_arm(q, f"scan pose at y {y_m * 1e3:+.0f} mm")
        try:
            laser = yield from self.capture(True, settle_s)
            scene = yield from self.capture(False, settle_s)
        finally:
            self.drivers.laser.set(False)
        base, q_now = self.base_pose(), self.q_arm()
        T_world_camera = np.asarray(planner.camera_pose(base, q_now), dtype=np.float64)
        T_shelf_camera = np.linalg.inv(T_world_shelf) @ T_world_camera
        view = View(T_world_camera, T_shelf_camera, base, q_now, y_m, laser.stamp_s)
        sensor = sensor_model(self.config)
        books = yield from offload(
            self, "perception", PERCEPTION_CHARGE_S, shelf_books, laser, scene, view, sensor
        )
        return Shot(view, books, laser, scene)

    def on_preempted(self) -> None:
        self.drivers.laser.set(False)
