"""The bench's injected faults fire in the physics world too (weld, swap, limp fingers)."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from bookbot_bt.bench.suite import load_suite
from bookbot_bt.bench.trial import run_trial
from bookbot_bt.drivers.sim import faults
from bookbot_bt.drivers.sim.physics.faults import LIMP_S, weld_name
from bookbot_bt.drivers.sim.physics.scene import book_body_name
from tests.physics.conftest import physics_world

pytestmark = pytest.mark.slow


def _pose(world: Any, book_id: str) -> Any:
    m, d = world.model, world.data
    body = m.body(book_body_name(book_id)).id
    T = np.eye(4)
    T[:3, :3] = d.xmat[body].reshape(3, 3)
    T[:3, 3] = d.xpos[body]
    return T


def test_a_stack_fault_welds_the_neighbour_to_the_held_book_where_it_stands() -> None:
    world = physics_world(0, fault={"kind": "stack", "book": "B1-1-05"})
    target = world.books["B1-1-05"]
    _, other = faults.neighbours(world, target)[0]
    world.faults._weld(target)
    assert world.fault_fired.startswith(f"stack: {other.id} comes out stuck to B1-1-05")
    assert world.data.eq_active[world.model.equality(weld_name(target.id, other.id)).id]
    relative = np.linalg.inv(_pose(world, target.id)) @ _pose(world, other.id)
    # the target alone is pulled up (three times the pair's weight, 0.3 s): the weld
    # brings the neighbour up with it, beside it as it stood
    body = world.model.body(book_body_name(target.id)).id
    for _ in range(150):
        world.data.xfrc_applied[body, 2] = 3 * 9.81 * (target.mass_kg + other.mass_kg)
        mujoco.mj_step(world.model, world.data)
    assert _pose(world, other.id)[2, 3] > other.T_world_book[2, 3] + 0.05
    after = np.linalg.inv(_pose(world, target.id)) @ _pose(world, other.id)
    assert np.linalg.norm(after[:3, 3] - relative[:3, 3]) < 0.01


def test_a_neighbour_fault_swaps_the_two_books_in_the_row() -> None:
    world = physics_world(0, fault={"kind": "neighbour", "book": "B1-1-05"})
    target = world.books["B1-1-05"]
    _, other = faults.neighbours(world, target)[0]
    pair = sorted([target, other], key=lambda b: -float(b.T_shelf_book[1, 3]))
    left_edge = float(pair[0].T_shelf_book[1, 3]) + pair[0].thickness_m / 2
    faults.swap(world, target, other)
    now = sorted([target, other], key=lambda b: -float(b.T_shelf_book[1, 3]))
    assert now[0] is pair[1]  # the right one is on the left now, flush with the pair's edge
    assert float(now[0].T_shelf_book[1, 3]) + now[0].thickness_m / 2 == pytest.approx(left_edge)
    assert np.allclose(_pose(world, now[0].id), now[0].T_world_book, atol=1e-9)


def test_an_injected_drop_fires_in_the_physics_world_and_the_tree_sees_it() -> None:
    record = run_trial(load_suite("easy"), 7000, verify=True, fault="drop", world="physics")
    assert record.world == "physics" and record.fault_fired
    assert record.on_floor >= 1 and not record.unnoticed  # caught: the tree failed
    assert "slipped out" in record.cause
    assert LIMP_S > 0.0
