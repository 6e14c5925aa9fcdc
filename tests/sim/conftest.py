"""Shared pieces of the simulation tests: the robot model, the sensor, worlds, a grasp rig."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from bookbot_bt.config import load_config
from bookbot_bt.drivers.interfaces import Device, JointTrajectory, Pose2D
from bookbot_bt.drivers.sim import SimSettings, SimWorld
from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, lean_of
from bookbot_bt.kinematics import BASE_JOINTS, FINGER_JOINTS, Robot
from bookbot_bt.library import LibraryMap
from bookbot_bt.perception import SensorModel

#: Fingers pointing down, closing along the shelf's y (left finger at +y): the gripper
#: frame's axes in the shelf frame (x_g = -z_S, y_g = -x_S, z_g = +y_S).
R_SHELF_GRIPPER = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot.load()


@pytest.fixture(scope="session")
def sensor() -> SensorModel:
    return SensorModel.from_yaml(load_config().sensor_path)


@pytest.fixture(scope="session")
def library() -> LibraryMap:
    return LibraryMap.load()


WorldFactory = Callable[..., SimWorld]


@pytest.fixture
def make_world(robot: Robot, sensor: SensorModel, library: LibraryMap) -> WorldFactory:
    """A world from settings overrides (``seed=3, waver_mm=0.0``...) and a start pose."""

    def make(start: Pose2D | None = None, **overrides: Any) -> SimWorld:
        settings = SimSettings.from_mapping(overrides)
        return SimWorld(library, settings, robot, sensor=sensor, start=start)

    return make


def run(
    world: SimWorld, seconds: float, device: Device | None = None, tick_s: float = 0.05
) -> None:
    """Step the world like the runner does, until ``seconds`` pass or ``device`` is done."""
    end = world.now_s + seconds
    while world.now_s < end - 1e-9:
        world.step_to(world.now_s + tick_s)
        if device is not None and not device.status().running:
            return


class GraspRig:
    """Drives a world through the paper's grasp: above the book, down, close, pull out.

    The gripper is put with its fingers pointing down over ``target`` (joint-space moves
    between IK solutions of the gripper frame), offset sideways by ``offset_m`` along the
    shelf's y, so that a test chooses where the fingertips land.
    """

    def __init__(self, world: SimWorld, shelf_id: str, board: int) -> None:
        self.world = world
        self.robot = world.robot
        self.shelf = world.library.shelf(shelf_id)
        self.board = board
        self.T_world_shelf = self.shelf.T_world_shelf(board)
        stand = world.library.stand_pose(shelf_id)
        world.place_robot(Pose2D(stand.x, stand.y, stand.yaw))

    def upright_books(self) -> list[SimBook]:
        return [
            b
            for b in self.world.board_books(self.shelf.id, self.board)
            if abs(lean_of(b.T_shelf_book)) < 1e-9
        ]

    def target(self, x_m: float, y_m: float, tip_z_m: float) -> Any:
        reach = self.robot.finger_geometry.reach_m
        T = np.eye(4)
        T[:3, :3] = R_SHELF_GRIPPER
        T[:3, 3] = (x_m, y_m, tip_z_m + reach)
        W = self.T_world_shelf @ T
        return pin.SE3(W[:3, :3], W[:3, 3])

    def solve(self, x_m: float, y_m: float, tip_z_m: float) -> FloatArray:
        w = self.world
        pose = w.base.true_pose
        q0 = self.robot.configuration(
            base=(pose.x, pose.y, pose.yaw), arm=w.arm.q, gripper_width_m=w.gripper.opening_m
        )
        q = self.robot.ik(
            self.target(x_m, y_m, tip_z_m), "gripper", q0=q0, fixed=(*BASE_JOINTS, *FINGER_JOINTS)
        )
        arm: FloatArray = np.array(self.robot.split(q).arm)
        return arm

    def line(self, points: list[tuple[float, float, float]]) -> JointTrajectory:
        rows = [np.array(self.world.arm.q)]
        for point in points:
            rows.append(self.solve(*point))
        limits = np.asarray(self.robot.velocity_limits)
        times = [0.0]
        for a, b in itertools.pairwise(rows):
            times.append(times[-1] + max(0.05, 1.3 * float(np.max(np.abs(b - a) / limits))))
        return JointTrajectory(self.robot.arm_joint_names, np.array(times), np.array(rows))

    def attempt(
        self,
        book: SimBook,
        offset_m: float = 0.0,
        margin_m: float = 0.003,
        depth_m: float = 0.05,
    ) -> None:
        """Open, come down over ``book`` (offset sideways) until the fingertips are
        ``depth_m`` below its top, grasp, pull out 0.3 m."""
        y = float(book.T_shelf_book[1, 3]) + offset_m
        self.attempt_at(
            y, book.spine_x_m + 0.02, book.height_m, book.thickness_m + margin_m, depth_m
        )

    def attempt_at(self, y: float, x: float, top: float, opening_m: float, depth_m: float) -> None:
        """The same at shelf (x, y) over books ``top`` high, with the fingers ``opening_m``."""
        w = self.world
        w.gripper.open_to(opening_m)
        run(w, 3.0, w.gripper)
        w.place_robot(w.base.true_pose, self.solve(x, y, top + 0.03))
        down = [(x, y, top + 0.03 - (0.03 + depth_m) * k / 8) for k in range(1, 9)]
        w.arm.follow(self.line(down))
        run(w, 10.0, w.arm)
        self.swing_status = w.arm.status()
        w.gripper.grasp()
        run(w, 3.0, w.gripper)
        pull = [(x - 0.02 * k, y, top - depth_m + 0.002 * k) for k in range(1, 16)]
        w.arm.follow(self.line(pull))
        run(w, 20.0, w.arm)


def angle_deg(value: float) -> float:
    return math.degrees(value)
