"""The physics world at rest: books stand still, nothing passes through a board or panel."""

from __future__ import annotations

import dataclasses
from typing import Any

import mujoco
import numpy as np
import pytest

from bookbot_bt.config import load_config
from bookbot_bt.drivers.sim.physics.world import PhysicsWorld
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.kinematics import Robot
from bookbot_bt.library import LibraryMap

pytestmark = pytest.mark.slow


def one_shelf_world(shelf_id: str, seed: int, books: str = "generate") -> PhysicsWorld:
    """A physics world of the shipped map cut down to one shelf (both boards full)."""
    config = load_config(None)
    library = LibraryMap.load(config.library_path)
    small = dataclasses.replace(library, shelves={shelf_id: library.shelf(shelf_id)})
    settings = SimSettings.from_mapping({"seed": seed, "world": "physics", "books": books})
    return PhysicsWorld(small, settings, Robot.load(config.robot_description_path))


@pytest.fixture(scope="module")
def shelf_b1() -> PhysicsWorld:
    return one_shelf_world("B1", 0)


def test_a_full_shelf_stands_for_60_simulated_seconds(shelf_b1: PhysicsWorld) -> None:
    m, d = shelf_b1.model, shelf_b1.data
    ids = shelf_b1._book_ids
    assert len(ids) >= 20
    start = d.xpos[ids].copy()
    for _ in range(round(60.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    moved = np.linalg.norm(d.xpos[ids] - start, axis=1)
    assert float(moved.max()) < 0.0005


def _kinetic_j(world: PhysicsWorld) -> float:
    m, d = world.model, world.data
    total = 0.0
    for body in world._book_ids:
        v = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body, v, 0)
        total += 0.5 * float(m.body_mass[body]) * float(v[3:] @ v[3:])
    return total


def test_awake_books_gain_no_energy_at_rest() -> None:
    world = one_shelf_world("A2", 3)  # a board whose leaning row had to settle
    m, d = world.model, world.data
    m.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    ids = world._book_ids
    start = d.xpos[ids].copy()
    energies = []
    for _ in range(4):
        for _ in range(250):
            mujoco.mj_step(m, d)
        energies.append(_kinetic_j(world))
    assert max(energies) < 1e-5  # J: a 0.3 kg book at 8 mm/s
    creep = np.linalg.norm(d.xpos[ids] - start, axis=1)
    assert float(creep.max()) < 0.0005  # MuJoCo's soft contacts creep, but slowly


def _throw(world: PhysicsWorld, book: Any, T_world: np.ndarray, velocity: np.ndarray) -> None:
    from bookbot_bt.drivers.sim.physics.scene import quat_of

    joint = world.model.body(f"book:{book.id}").jntadr[0]
    qpos, dof = world.model.jnt_qposadr[joint], world.model.jnt_dofadr[joint]
    world.data.qpos[qpos : qpos + 3] = T_world[:3, 3]
    world.data.qpos[qpos + 3 : qpos + 7] = quat_of(T_world[:3, :3])
    world.data.qvel[dof : dof + 3] = velocity
    world.data.qvel[dof + 3 : dof + 6] = 0.0
    mujoco.mj_forward(world.model, world.data)


def test_no_book_passes_through_a_panel_or_a_board() -> None:
    world = one_shelf_world("B3", 0, books="listed")  # board 0 as listed, board 1 empty
    shelf = world.library.shelf("B3")
    m, d = world.model, world.data
    books = world.boards[("B3", 0)]
    assert not world.boards[("B3", 1)]
    thin = min(books, key=lambda b: b.thickness_m)
    thick = max(books, key=lambda b: b.thickness_m)
    T_board = shelf.T_world_shelf(1)
    # the thinnest book thrown along the empty board at 3 m/s into the right panel
    T = np.eye(4)
    T[:3, 3] = (0.02, -shelf.length_m / 2 + 0.10, 0.002)
    _throw(world, thin, T_board @ T, T_board[:3, :3] @ np.array([0.0, -3.0, 0.0]))
    # the thickest dropped flat onto the board at 3 m/s (a fall of 0.46 m)
    T = np.eye(4)
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]  # lying on its cover
    T[:3, 3] = (0.02, 0.1, 0.05)
    _throw(world, thick, T_board @ T, np.array([0.0, 0.0, -3.0]))
    lowest_y, lowest_z = np.inf, np.inf
    for _ in range(round(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
        world._sync(force=True)
        lowest_y = min(lowest_y, float(thin.bounds()[0][1]))
        low = np.linalg.inv(T_board) @ np.append(d.xpos[m.body(f"book:{thick.id}").id], 1.0)
        lowest_z = min(lowest_z, float(low[2]))
    # thin's bounds are in board 0's frame; the panels span both boards alike
    assert lowest_y > -shelf.length_m / 2 - 0.005  # at 3 m/s soft contacts give 3 mm
    assert lowest_z > thick.thickness_m / 2 - 0.005  # its middle stays above the board
    assert world.truth().book(thick.id).place == "shelf"
