"""Collision checks of the robot against the shelf, through Pinocchio's geometry model.

The robot's collision boxes come from the URDF; each obstacle of a `ShelfModel` becomes a
``coal.Box`` fixed in the world. Every robot body is paired with every obstacle, and the
arm's far links (the forearm onward) with the base body and the riser; the rest of the
robot is not checked against itself. A hit names the robot link and the obstacle (for a
self-collision, the base's link).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.errors import CollisionError
from bookbot_bt.kinematics.robot import FloatArray, PerThread, Robot
from bookbot_bt.kinematics.shelf import ShelfModel

#: Largest joint change between two checked samples of a motion (rad or m).
CHECK_STEP = 0.02
#: The robot's body, and the arm's links that can reach it.
BODY_LINKS = ("base_link", "riser_link")
FAR_ARM_LINKS = (
    "link3",
    "link4",
    "hand_link",
    "gripper_link",
    "finger_left_link",
    "finger_right_link",
)


def link_name(geometry_name: str) -> str:
    """The link a URDF collision body belongs to ("link3_0" -> "link3")."""
    head, _, tail = geometry_name.rpartition("_")
    return head if tail.isdigit() else geometry_name


def _part_name(geometry_name: str) -> str:
    """An obstacle's own name, or the robot link of one of the robot's bodies."""
    if geometry_name.startswith("obstacle:"):
        return geometry_name.removeprefix("obstacle:")
    return link_name(geometry_name)


class CollisionChecker:
    """The robot's collision bodies against one shelf model's obstacles."""

    def __init__(self, robot: Robot, shelf: ShelfModel, *, ignore: Sequence[str] = ()) -> None:
        """Pair every robot body with every obstacle not in ``ignore``."""
        self.robot = robot
        self.shelf = shelf
        model = robot.collision_model.copy()
        self.robot_geometries = list(range(model.ngeoms))
        links = [link_name(g.name) for g in model.geometryObjects]
        for body in (k for k, link in enumerate(links) if link in BODY_LINKS):
            for part in (k for k, link in enumerate(links) if link in FAR_ARM_LINKS):
                model.addCollisionPair(pin.CollisionPair(part, body))
        self.obstacle_names: list[str] = []
        for box in shelf.boxes:
            if box.name in ignore:
                continue
            shape = coal.Box(*(float(v) for v in box.size_m))
            geometry = pin.GeometryObject(f"obstacle:{box.name}", 0, 0, box.T_world_box, shape)
            index = model.addGeometryObject(geometry)
            self.obstacle_names.append(box.name)
            for robot_index in self.robot_geometries:
                model.addCollisionPair(pin.CollisionPair(robot_index, index))
        self.model = model
        self._data = PerThread(model.createData)
        self._pairs = [
            (model.geometryObjects[p.first].name, model.geometryObjects[p.second].name)
            for p in model.collisionPairs
        ]

    @property
    def data(self) -> Any:
        """The calling thread's geometry data (see `PerThread`)."""
        return self._data.get()

    def first_collision(self, q: FloatArray) -> tuple[str, str] | None:
        """(robot link, obstacle) of a collision at ``q``, or None."""
        if not self._pairs:
            return None
        hit = pin.computeCollisions(
            self.robot.model, self.robot.data, self.model, self.data, np.asarray(q), True
        )
        if not hit:
            return None
        for k, result in enumerate(self.data.collisionResults):
            if result.isCollision():
                first, second = self._pairs[k]
                return link_name(first), _part_name(second)
        return None  # pragma: no cover  (computeCollisions said there was one)

    def check_path(
        self, waypoints: Sequence[FloatArray], *, phase: str, times_s: Any = None
    ) -> None:
        """Check a joint path, densely between waypoints; raise CollisionError on a hit.

        Args:
            waypoints: full configurations, in order.
            phase: named in the error.
            times_s: the waypoints' times (for the error's time), or None.
        """
        points = [np.asarray(p, dtype=np.float64) for p in waypoints]
        times = np.arange(len(points), dtype=np.float64) if times_s is None else np.asarray(times_s)
        for k, point in enumerate(points):
            if k == 0:
                samples = [(point, float(times[0]))]
            else:
                previous = points[k - 1]
                count = max(1, int(np.ceil(float(np.max(np.abs(point - previous))) / CHECK_STEP)))
                samples = [
                    (
                        previous + (point - previous) * (i / count),
                        float(times[k - 1] + (times[k] - times[k - 1]) * i / count),
                    )
                    for i in range(1, count + 1)
                ]
            for q, t in samples:
                hit = self.first_collision(q)
                if hit is not None:
                    raise CollisionError(hit[0], hit[1], phase=phase, time_s=t)

    def distance(self, q: FloatArray, link: str, obstacle: str) -> float:
        """Smallest distance between a robot link's body and an obstacle (m, <= 0 touching)."""
        pin.updateGeometryPlacements(
            self.robot.model, self.robot.data, self.model, self.data, np.asarray(q)
        )
        for k, (first, second) in enumerate(self._pairs):
            if link_name(first) == link and second == f"obstacle:{obstacle}":
                pin.computeDistance(self.model, self.data, k)
                return float(self.data.distanceResults[k].min_distance)
        raise KeyError(f"no pair of link {link!r} and obstacle {obstacle!r}")
