"""The physics world's devices: servos that track and stall, fingers that hold by friction."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.physics.arm import SETTLED_RAD
from bookbot_bt.drivers.sim.physics.scene import quat_of
from bookbot_bt.drivers.sim.physics.world import PhysicsWorld
from tests.physics.conftest import physics_world

#: The arm folded, the fingers pointing forward (j6 = 0), away from the hand's body.
FORWARD = np.array([0.0, -1.2, 2.2, 0.0, -1.0, 0.0])
AISLE = Pose2D(0.3, 0.0, 0.0)


def _book_between_the_fingers(world: PhysicsWorld) -> Any:
    """Put a book (from A1, at rest) between the open fingers, its foot at their base."""
    world.place_robot(AISLE, FORWARD, 0.06)
    world.step_to(world.now_s + 0.3)
    hand = world.hand()
    book = world.boards[("A1", 0)][0]
    Rp = hand.plate_left[:3, :3]
    centre = 0.5 * (hand.plate_left[:3, 3] + hand.plate_right[:3, 3])
    depth_axis = np.cross(Rp[:, 2], Rp[:, 0])
    R = np.column_stack([depth_axis, Rp[:, 2], Rp[:, 0]])  # thickness across the fingers
    origin = centre - 0.035 * Rp[:, 0] - 0.5 * book.depth_m * depth_axis
    m, d = world.model, world.data
    joint = m.body(f"book:{book.id}").jntadr[0]
    a, v = m.jnt_qposadr[joint], m.jnt_dofadr[joint]
    d.qpos[a : a + 3] = origin
    d.qpos[a + 3 : a + 7] = quat_of(R)
    d.qvel[v : v + 6] = 0.0
    mujoco.mj_forward(m, d)
    world._contacts = None
    return book


def _height(world: PhysicsWorld, book: Any) -> float:
    return float(world.data.xpos[world.model.body(f"book:{book.id}").id][2])


def _lift(world: PhysicsWorld) -> None:
    q = np.array(world.arm.joint_positions())
    q[1] -= 0.2  # the shoulder raises the hand by about 0.1 m
    world.arm.move_to(q.tolist())
    world.step_to(world.now_s + 3.0)


def test_a_grasped_book_is_carried_by_the_pads_friction() -> None:
    world = physics_world(0)
    book = _book_between_the_fingers(world)
    world.gripper.grasp(force_n=10.0)
    world.step_to(world.now_s + 1.0)
    assert world.gripper.status().done and world.gripper.holding()
    assert world.gripper.width() == pytest.approx(book.thickness_m, abs=0.001)
    z0 = _height(world, book)
    _lift(world)
    assert world.arm.status().done
    assert _height(world, book) - z0 > 0.08
    truth = world.truth()
    assert [b.id for b in truth.in_gripper] == [book.id] and truth.holding


def test_a_book_slips_out_of_pads_too_slippery_for_its_weight() -> None:
    world = physics_world(0, friction=0.05)  # 2 x 0.05 x 10 N = 1 N < its weight
    book = _book_between_the_fingers(world)
    assert book.mass_kg * 9.81 > 1.0
    z0 = _height(world, book)
    world.gripper.grasp(force_n=10.0)
    world.step_to(world.now_s + 1.0)
    _lift(world)
    assert _height(world, book) < z0 - 0.05  # it fell instead of rising with the hand
    assert book.id not in [b.id for b in world.truth().in_gripper]


def test_closing_on_nothing_closes_and_holds_nothing() -> None:
    world = physics_world(1)
    world.place_robot(AISLE, FORWARD, 0.05)
    world.gripper.grasp(force_n=10.0)
    world.step_to(world.now_s + 2.0)
    assert world.gripper.status().done
    assert world.gripper.width() < 0.001 and not world.gripper.holding()
    assert world.truth().in_gripper == ()


def test_the_arm_reaches_its_goal_and_its_encoders_do_not_see_the_waver() -> None:
    world = physics_world(2, waver_mm=3.0)
    world.place_robot(AISLE, FORWARD, 0.0)
    goal = FORWARD + np.array([0.3, 0.2, -0.3, 0.2, 0.3, 0.5])
    world.arm.move_to(goal)
    world.step_to(world.now_s + 6.0)
    assert world.arm.status().done
    measured = np.array(world.arm.joint_positions())
    assert np.all(np.abs(measured - goal) < SETTLED_RAD)
    # the hand is where the encoders say, moved by the waver they do not see
    true_hand = world.hand()["hand"][:3, 3]
    pose = world.base.true_pose
    believed = world.hand_model.poses(pose, measured, 0.0, np.zeros(3))["hand"][:3, 3]
    waver = world.waver.offset(world.now_s)
    assert np.linalg.norm(waver) > 0.001
    assert np.linalg.norm(true_hand - believed - waver) < 0.0005


def test_a_motion_into_the_shelf_overloads_the_blocked_joint() -> None:
    world = physics_world(0)
    world.place_robot(Pose2D(1.5, 0.55, np.pi / 2), FORWARD, 0.0)  # before A1, facing it
    goal = FORWARD.copy()
    goal[1], goal[2] = 0.3, 0.6  # reach far into the shelf
    world.arm.move_to(goal)
    peak = 0.0
    while world.arm.status().running and world.now_s < 8.0:
        world.step_to(world.now_s + 0.05)
        peak = max(peak, float(np.abs(world.arm.joint_loads()).max()))
    status = world.arm.status()
    assert status.failed and "overload after" in status.reason
    assert peak > 0.8  # the load readings showed the press before the servo gave up
    held = np.array(world.arm.joint_positions())
    world.step_to(world.now_s + 1.0)  # the servos hold where the arm stopped
    assert np.allclose(world.arm.joint_positions(), held, atol=0.01)


def test_the_same_seed_makes_the_same_world_and_motion() -> None:
    def run() -> Any:
        world = physics_world(3)
        world.base.move_to(Pose2D(1.0, 0.3, 0.5))
        world.arm.move_to(FORWARD)
        world.step_to(4.0)
        return world.truth()

    first, second = run(), run()
    assert first.base_pose == second.base_pose
    assert np.array_equal(first.arm_q, second.arm_q)
    for book_id, book in first.books.items():
        assert np.array_equal(book.T_world_book, second.books[book_id].T_world_book)


def test_truth_has_the_geometric_worlds_shape(world0: PhysicsWorld) -> None:
    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.sim.build import build_world

    geometric = build_world(load_config(None).with_sim(seed=0)).truth()
    physics = world0.truth()
    assert type(physics) is type(geometric)
    assert set(physics.books) == set(geometric.books)
    for field in geometric.__dataclass_fields__:
        assert type(getattr(physics, field)) is type(getattr(geometric, field)), field
    book = next(iter(physics.books.values()))
    assert type(book) is type(next(iter(geometric.books.values())))
