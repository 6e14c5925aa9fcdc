"""Taking one view of a shelf: scan pose, laser on and off frames, books located.

Shared by `scan_shelf` (several views, merged) and `verify_taken` (one more look where
the book stood). The frames pass to `bookbot_bt.perception.locate_books`; the books come
back in the camera frame and are put in the board's shelf frame with the camera's pose.
"""

from __future__ import annotations

from collections.abc import Generator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, Frame
from bookbot_bt.skills.support.arm import ArmSkill
from bookbot_bt.skills.support.books import ShelfBook, View, to_shelf
from bookbot_bt.skills.support.context import library_map, sensor_model
from bookbot_bt.skills.support.steps import SkillFailed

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

    def capture(self, laser_on: bool, settle_s: float) -> Generator[None, None, Frame]:
        """Switch the laser, wait ``settle_s``, and take a frame exposed after the switch."""
        self.drivers.laser.set(laser_on)
        switched_s = self.clock.now()
        yield from self.wait_s(settle_s)
        frame: Frame = self.drivers.camera.capture()
        if frame.laser_on != laser_on or frame.stamp_s < switched_s - 1e-9:
            yield from self.wait_s(settle_s)
            frame = self.drivers.camera.capture()
            if frame.laser_on != laser_on:
                state = "on" if laser_on else "off"
                raise SkillFailed(f"the camera gives no frame with the laser {state}")
        return frame

    def look(
        self, shelf: str, board: int, y_m: float, distance_m: float, settle_s: float
    ) -> Generator[None, None, Shot]:
        """Move the camera in front of shelf y ``y_m`` and find the books there."""
        T_world_shelf = self.shelf_transform(shelf, board)
        planner = self.planner()
        q = planner.scan_pose(T_world_shelf, y_m, distance_m, self.base_pose(), self.q_arm())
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
        poses = locate(laser.image, scene.image, sensor)
        normal = tuple(float(v) for v in sensor.laser_normal)
        books = tuple(to_shelf(pose, view, normal, float(sensor.laser_offset_m)) for pose in poses)
        return Shot(view, books, laser, scene)

    def on_preempted(self) -> None:
        self.drivers.laser.set(False)
