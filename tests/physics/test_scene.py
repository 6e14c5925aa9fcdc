"""The generated model: the same books and robot as the geometric world, paper and wood."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.physics import scene
from bookbot_bt.drivers.sim.physics.world import PhysicsWorld
from tests.physics.conftest import physics_world


def test_every_book_of_the_geometric_world_is_a_body_of_its_mass(world0: PhysicsWorld) -> None:
    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.sim.build import build_world

    geometric = build_world(load_config(None).with_sim(seed=0))
    assert set(geometric.books) == set(world0.books)
    for book_id, book in geometric.books.items():
        body = world0.model.body(scene.book_body_name(book_id))
        assert body.mass[0] == pytest.approx(book.mass_kg)
        assert np.allclose(world0.generated[book_id], book.T_shelf_book)


def test_the_mjcf_compiles_again_to_the_same_model(world0: PhysicsWorld) -> None:
    model = mujoco.MjModel.from_xml_string(world0.mjcf())
    assert (model.nbody, model.ngeom, model.nu) == (
        world0.model.nbody,
        world0.model.ngeom,
        world0.model.nu,
    )


def test_the_arm_is_the_urdf_pinocchio_uses(world0: PhysicsWorld) -> None:
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = rng.uniform(-1.0, 1.0, 6)
        base = Pose2D(*rng.uniform(-2.0, 2.0, 3))
        opening = float(rng.uniform(0.0, 0.07))
        world0.place_robot(base, q, opening)
        hand = world0.hand_model.poses(base, q, opening, np.zeros(3))
        for name in ("finger_left_link", "finger_right_link", "gripper_link"):
            body = world0.model.body(name).id
            frame = "gripper" if name == "gripper_link" else name
            assert np.allclose(world0.data.xpos[body], hand[frame][:3, 3], atol=1e-9)
            assert np.allclose(world0.data.xmat[body].reshape(3, 3), hand[frame][:3, :3])
        assert world0.opening_m() == pytest.approx(opening)


def test_servo_limits_are_the_urdf_efforts(world0: PhysicsWorld) -> None:
    model = world0.robot.model
    for name in (*scene.ARM_JOINTS, *scene.FINGER_JOINTS):
        effort = model.effortLimit[model.joints[model.getJointId(name)].idx_v]
        assert world0.model.actuator(name).forcerange[1] == pytest.approx(effort)


def _kind(model: Any, geom: int) -> str:
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom) or ""
    if name.startswith("finger_"):
        return "pad"
    if "/board" in name or "/panel" in name or "/back" in name:
        return "wood"
    return "paper"


def test_contacts_take_the_friction_of_their_pair() -> None:
    world = physics_world(2, friction=0.8)
    m, d = world.model, world.data
    m.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)  # sleeping books make no contacts
    book = world.boards[("A1", 0)][3]
    # the open fingers around the book's top, then closed on it
    T = book.T_world_book
    mujoco.mj_forward(m, d)
    seen: dict[frozenset[str], float] = {}
    for i in range(d.ncon):
        c = d.contact[i]
        seen[frozenset(_kind(m, g) for g in (c.geom1, c.geom2))] = float(c.friction[0])
    assert seen[frozenset({"paper", "wood"})] == pytest.approx(world.settings.board_friction)
    assert seen[frozenset({"paper"})] == pytest.approx(world.settings.paper_friction)
    pad = m.geom("finger_left_plate")
    assert pad.friction[0] == pytest.approx(0.8)
    # higher priority decides a pair's friction in MuJoCo: pads over paper and wood
    assert pad.priority[0] > m.geom("A1/board0").priority[0] > m.geom(f"{book.id}:box").priority[0]
    assert T[2, 3] == pytest.approx(world.library.shelf("A1").board(0).height_m, abs=0.01)
