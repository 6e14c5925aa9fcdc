"""What the geometric and the physics worlds share: the hand's workplace, the event log,
the camera's recent poses, where the robot starts.

`WorldCommon` is a mixin of both `drivers.sim.world.SimWorld` and
`drivers.sim.physics.world.PhysicsWorld`: it needs their ``library``, ``settings``,
``hand_model``, ``now_s``, ``events``, ``timeline``, ``_cameras`` and ``hand()``.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.geometry import FloatArray
from bookbot_bt.drivers.sim.hand import HandModel, HandPoses
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.library import LibraryMap, Shelf

#: How far outside its front edge a shelf still counts as the hand's workplace, m.
NEAR_SHELF_M = 0.15
#: Far from every shelf the worlds step this long at once, s.
QUIET_STEP_S = 0.05
#: "Far": the fingertips are at least this far from every shelf, m.
QUIET_M = 0.3


class WorldCommon:
    """The parts of a simulated world that do not depend on how contacts are decided."""

    library: LibraryMap
    settings: SimSettings
    hand_model: HandModel
    now_s: float
    events: list[str]
    timeline: list[tuple[float, str, str]]
    _cameras: deque[tuple[float, FloatArray]]

    def hand(self) -> HandPoses:
        raise NotImplementedError

    def log(self, t: float, text: str) -> None:
        self.events.append(f"{t:8.3f} s  {text}")

    def mark(self, kind: str, detail: str = "") -> None:
        """Note a device event on the timeline (benchmarks charge and judge by it)."""
        self.timeline.append((self.now_s, kind, detail))

    def start_pose(self) -> Pose2D:
        """Where the settings put the robot at time 0."""
        start: Any = self.settings.start
        if isinstance(start, tuple):
            return Pose2D(*start)
        return self.library.pose(start)

    # --- the camera's past -----------------------------------------------------------
    def camera_pose_at(self, t_s: float) -> tuple[float, FloatArray]:
        """The camera's true pose at (about) ``t_s``, not later than now: (time, pose)."""
        if t_s >= self.now_s - 1e-9 or not self._cameras:
            return self.now_s, self.hand()["camera"]
        for when, pose in reversed(self._cameras):
            if when <= t_s + 1e-9:
                return when, pose
        return self._cameras[0]

    def remember_camera(self, pose: FloatArray) -> None:
        """Keep the camera's recent poses while frames show the past (``latency_ms``)."""
        latency = self.settings.latency_s
        if latency <= 0.0:
            return
        self._cameras.append((self.now_s, pose))
        while len(self._cameras) > 2 and self._cameras[1][0] < self.now_s - latency - 0.1:
            self._cameras.popleft()

    # --- where the hand is -------------------------------------------------------------
    def tips(self, hand: HandPoses) -> FloatArray:
        """The middle between the two fingertips, world frame."""
        half = 0.5 * self.hand_model.geometry.length_m
        left = hand.plate_left[:3, 3] + half * hand.plate_left[:3, 0]
        right = hand.plate_right[:3, 3] + half * hand.plate_right[:3, 0]
        out: FloatArray = 0.5 * (left + right)
        return out

    def shelf_at(self, x_m: float, y_m: float, margin_m: float) -> str:
        """The id of a shelf whose footprint grown by ``margin_m`` holds the point, or ""."""
        for shelf in self.library.shelves.values():
            if shelf.contains(x_m, y_m, margin_m):
                return shelf.id
        return ""

    def workplace(self, point_world: FloatArray) -> tuple[Shelf, int] | None:
        """The shelf and board a point of the hand is at (None: in the aisle)."""
        for shelf in self.library.shelves.values():
            sx, sy = shelf.to_shelf(float(point_world[0]), float(point_world[1]))
            if -NEAR_SHELF_M <= sx <= shelf.depth_m and abs(sy) <= shelf.length_m / 2 + 0.05:
                board = shelf.board_at_height(float(point_world[2]) + 0.005)
                return shelf, board.index
        return None

    def far_from_shelves(self, tips: FloatArray) -> bool:
        """Whether the fingertips are more than `QUIET_M` from every shelf (nothing can
        touch anything for a while: the worlds take longer steps)."""
        for shelf in self.library.shelves.values():
            sx, sy = shelf.to_shelf(float(tips[0]), float(tips[1]))
            dx = max(-NEAR_SHELF_M - sx, 0.0, sx - shelf.depth_m)
            dy = max(abs(sy) - shelf.length_m / 2 - 0.05, 0.0)
            if math.hypot(dx, dy) < QUIET_M:
                return False
        return True
