"""A test rig: stub drivers, a stub planner, a sim clock, a fake perception, tiny trees."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import py_trees
import pytest

from bookbot_bt import lockstep
from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.interfaces import DriverSet
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.support import scan, work
from tests.skills.stubs import StubArm, StubBase, StubGripper, StubLaser, StubPlanner, stub_drivers

Status = py_trees.common.Status

#: Half the camera's field of view across the shelf at 0.25 m (m).
HALF_VIEW_M = 0.13


class InlinePool:
    """An executor that runs each job when it is submitted (a scripted rig's worker)."""

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        future: Future[Any] = Future()
        try:
            future.set_result(fn(*args))
        except Exception as error:
            future.set_exception(error)
        return future


@dataclass
class Book:
    """A book of the fake world, in the shelf frame (y of its edges, depth, lean)."""

    y_left_m: float
    y_right_m: float
    spine_x_m: float = 0.0
    lean: float = 0.0


@dataclass
class Rig:
    """Everything a skill needs, scripted; ``books`` is what the fake perception sees."""

    clock: SimClock = field(default_factory=SimClock)
    planner: StubPlanner = field(default_factory=StubPlanner)
    books: list[Book] = field(default_factory=list)
    drivers: DriverSet = field(init=False)
    located: int = 0

    def __post_init__(self) -> None:
        self.drivers = stub_drivers(self.clock)

    @property
    def base(self) -> StubBase:
        assert isinstance(self.drivers.base, StubBase)
        return self.drivers.base

    @property
    def arm(self) -> StubArm:
        assert isinstance(self.drivers.arm, StubArm)
        return self.drivers.arm

    @property
    def gripper(self) -> StubGripper:
        assert isinstance(self.drivers.gripper, StubGripper)
        return self.drivers.gripper

    @property
    def laser(self) -> StubLaser:
        assert isinstance(self.drivers.laser, StubLaser)
        return self.drivers.laser

    def locate(self, laser_image: Any, scene_image: Any, sensor: Any) -> list[BookPose]:
        """The fake perception: the world's books as the camera at the arm's pose sees them."""
        self.located += 1
        T = self.planner.camera_pose(self.base.odometry(), self.arm.joint_positions())
        T_shelf_camera = np.linalg.inv(self.planner.T_world_shelf) @ T
        cam_y, cam_x = float(T_shelf_camera[1, 3]), float(T_shelf_camera[0, 3])
        seen = []
        for book in sorted(self.books, key=lambda b: -b.y_left_m):
            left, right = book.y_left_m - cam_y, book.y_right_m - cam_y
            if right > HALF_VIEW_M or left < -HALF_VIEW_M:
                continue
            partial = left > HALF_VIEW_M or right < -HALF_VIEW_M
            left, right = min(left, HALF_VIEW_M), max(right, -HALF_VIEW_M)
            seen.append(
                BookPose(
                    y_left=left,
                    y_right=right,
                    spine_x=book.spine_x_m - cam_x,
                    lean=book.lean,
                    thickness=left - right,
                    partial=partial,
                )
            )
        return seen

    def install(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(scan, "locate", self.locate)
        # A scripted stand-in has no world to keep in step: its offloaded work (stub
        # planning, the fake perception) runs at submission, so a test counts the ticks
        # of the skill's own steps. tests/skills/test_work.py tests the real pool.
        monkeypatch.setattr(work, "pool", lambda: InlinePool())

    def tree(self, *skills: Skill) -> py_trees.behaviour.Behaviour:
        """A sequence of ``skills``, set up with the rig's clock, drivers and planner."""
        root = py_trees.composites.Sequence("test", memory=True, children=list(skills))
        for node in root.iterate():
            node.setup(clock=self.clock, drivers=self.drivers, robot=self.planner, config=None)
        return root

    def tick(self, root: py_trees.behaviour.Behaviour, dt_s: float = 0.05) -> Status:
        lockstep.settle(self.clock)  # as the executive does between ticks
        root.tick_once()
        self.clock.advance(dt_s)
        return root.status

    def run(self, root: py_trees.behaviour.Behaviour, limit: int = 200) -> list[Status]:
        """Tick until the root ends; every root status on the way."""
        statuses = []
        for _ in range(limit):
            statuses.append(self.tick(root))
            if statuses[-1] != Status.RUNNING:
                return statuses
        raise AssertionError(f"still running after {limit} ticks")


def blackboard(key: str) -> Any:
    """A value of the global blackboard (None when absent)."""
    return py_trees.blackboard.Blackboard.storage.get(key)


def put(key: str, value: Any) -> None:
    py_trees.blackboard.Blackboard.storage[key] = value


def shelf_of(books: Sequence[tuple[float, float]]) -> list[Book]:
    """Books with the given (y_left, y_right) spans, in mm."""
    return [Book(left / 1e3, right / 1e3) for left, right in books]
