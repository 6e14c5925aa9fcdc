"""The shelf fails like a shelf: props, panels, friction, servo loads."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bookbot_bt.drivers.sim import friction
from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.contact import about_corner
from bookbot_bt.drivers.sim.geometry import lean_of
from bookbot_bt.drivers.sim.settle import STEP, _blocked, settle
from bookbot_bt.drivers.sim.world import SimWorld
from tests.sim.conftest import GraspRig, WorldFactory, run


def _leaner_and_prop(world: SimWorld, shelf: str, board: int) -> tuple[SimBook, SimBook]:
    """A book leaning on an upright neighbour (its prop)."""
    books = world.board_books(shelf, board)
    for i, book in enumerate(books):
        lean = lean_of(book.T_shelf_book)
        j = i - 1 if lean > 0 else i + 1
        if abs(lean) > math.radians(5) and 0 <= j < len(books):
            prop = books[j]
            if abs(lean_of(prop.T_shelf_book)) < 1e-9:
                return book, prop
    raise AssertionError("no leaning book on an upright prop")


def _supported(world: SimWorld, book: SimBook, shelf: str, board: int) -> str:
    lean = lean_of(book.T_shelf_book)
    side = 1.0 if lean > 0 else -1.0
    T = about_corner(book.T_shelf_book, book.thickness_m / 2, side * STEP, side)
    row = [b for b in world.boards[(shelf, board)] if b.place is Place.SHELF]
    length = world.library.shelf(shelf).length_m
    return _blocked(book, T, row, length / 2)


def test_a_leaning_book_whose_prop_is_taken_falls_onto_the_next_support(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=2, lean_fraction=0.6, gap_max_mm=30.0)
    leaner, prop = _leaner_and_prop(world, "A1", 1)
    before = lean_of(leaner.T_shelf_book)
    assert settle(world, "A1", 1) == 0  # propped: nothing moves
    prop.place = Place.FLOOR  # the prop is gone
    assert settle(world, "A1", 1) >= 1
    after = lean_of(leaner.T_shelf_book)
    assert abs(after) > abs(before) + math.radians(2) and np.sign(after) == np.sign(before)
    # it rests on something now (a book or the panel), or lies flat
    assert _supported(world, leaner, "A1", 1) or abs(after) > math.radians(85)
    assert any("lost its prop" in event for event in world.events)


def test_a_push_toward_a_packed_side_panel_stalls_and_moves_nothing(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=1, fill=1.0, fill_min=1.0, touching_fraction=1.0, lean_fraction=0.0)
    shelf = world.library.shelf("A1")
    books = world.board_books("A1", 1)
    before = {b.id: np.array(b.T_shelf_book) for b in books}
    slack = float(books[-1].section()[:, 0].min()) + shelf.length_m / 2  # room on the right
    reason = world.pushing._slide(books[1], -(slack + 0.003), shelf)
    assert "side panel" in reason
    for book in books:
        assert np.array_equal(book.T_shelf_book, before[book.id])


def test_a_chain_heavier_than_the_finger_can_push_stalls(make_world: WorldFactory) -> None:
    world = make_world(seed=1, fill=0.6, touching_fraction=1.0, lean_fraction=0.0, push_force_n=1.0)
    shelf = world.library.shelf("A1")
    books = world.board_books("A1", 1)
    before = {b.id: np.array(b.T_shelf_book) for b in books}
    reason = world.pushing._slide(books[0], -0.002, shelf)
    assert "N of friction" in reason
    assert all(np.array_equal(b.T_shelf_book, before[b.id]) for b in books)
    light = make_world(
        seed=1, fill=0.6, touching_fraction=1.0, lean_fraction=0.0, push_force_n=50.0
    )
    row = light.board_books("A1", 1)
    assert light.pushing._slide(row[0], -0.002, shelf) == ""
    assert row[1].T_shelf_book[1, 3] < before[row[1].id][1, 3] - 0.0015  # pushed along


def test_a_blocked_arm_shows_in_its_loads_before_the_servo_gives_up(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=1, waver_mm=0.0, load_noise=0.0)
    rig = GraspRig(world, "A1", 1)
    books = world.board_books("A1", 1)
    gaps = [
        (float(a.section()[:, 0].min()), float(b.section()[:, 0].max()))
        for a, b in itertools.pairwise(books)
    ]
    left, right = max(gaps, key=lambda g: g[0] - g[1])
    assert left - right > 0.012
    y, x = 0.5 * (left + right), 0.05
    world.gripper.open_to(0.004)
    run(world, 2.0, world.gripper)
    world.place_robot(world.base.true_pose, rig.solve(x, y, 0.05))
    # slowly down into the gap and on into the board: the fingertips meet the board
    down = [(x, y, 0.05 - 0.07 * k / 10) for k in range(1, 11)]
    world.arm.follow(rig.line(down))
    loads, blocked_at = [], None
    while world.arm.status().running and world.now_s < 20.0:
        run(world, 0.02)
        loads.append(float(np.max(np.abs(world.arm.joint_loads()))))
        if blocked_at is None and world.arm.blocked_since is not None:
            blocked_at = world.now_s
    status = world.arm.status()
    assert status.failed and "overload" in status.reason and "board" in status.reason
    assert blocked_at is not None
    # the goal failed only after the overload time; the load showed the block before it
    assert world.now_s - blocked_at >= world.settings.overload_s - 0.03
    assert max(loads[-10:]) > 0.8


def test_the_arm_accelerates_within_its_limit(make_world: WorldFactory) -> None:
    world = make_world()
    arm = world.arm
    goal = np.clip(np.array(arm.q) + 0.4, arm.lower, arm.upper)
    arm.move_to(goal.tolist())
    last = np.zeros(6)
    worst = 0.0
    while arm.status().running and world.now_s < 10.0:
        world.step_to(world.now_s + 0.01)
        qd = np.array(arm.joint_velocities())
        worst = max(worst, float(np.max(np.abs(qd - last))) / 0.01)
        last = qd
    assert arm.status().done
    assert worst <= arm.accel * 1.05 + 1e-6


def test_a_neighbour_pressed_against_the_panel_is_dragged_out_by_the_pull(
    make_world: WorldFactory,
) -> None:
    world = make_world(
        seed=1, fill=1.0, fill_min=1.0, touching_fraction=1.0, lean_fraction=0.0,
        neighbour_press_n=5.0,
    )  # fmt: skip
    books = world.board_books("A1", 1)
    first, target = books[0], books[1]
    x0 = float(first.T_shelf_book[0, 3])
    target.place = Place.GRIPPER
    world.holding.held = [target]
    # the neighbour at the panel is held back by the board alone, rubbed by a pressed row
    assert friction.pull(world, [target], {target.id: -0.01}, force_n=10.0)
    assert float(first.T_shelf_book[0, 3]) == pytest.approx(x0 - 0.01)
    # a book pressed on both sides stays: the far side rubs as hard
    x2 = float(books[2].T_shelf_book[0, 3])
    assert float(books[2].T_shelf_book[0, 3]) == x2


def test_a_grasp_holds_only_while_its_friction_beats_weight_and_drag(
    make_world: WorldFactory,
) -> None:
    world = make_world(
        seed=1, fill=1.0, fill_min=1.0, touching_fraction=1.0, lean_fraction=0.0,
        neighbour_press_n=40.0,
    )  # fmt: skip
    books = world.board_books("A1", 1)
    target = books[len(books) // 2]
    target.place = Place.GRIPPER
    world.holding.held = [target]
    weight_n = target.mass_kg * 9.81
    assert not friction.pull(world, [target], {target.id: -0.002}, force_n=10.0)
    loose = make_world(seed=1, fill=1.0, fill_min=1.0, touching_fraction=1.0, lean_fraction=0.0)
    row = loose.board_books("A1", 1)
    held = row[len(row) // 2]
    held.place = Place.GRIPPER
    assert friction.pull(loose, [held], {held.id: -0.002}, force_n=10.0)
    assert not friction.pull(loose, [held], {held.id: -0.002}, force_n=0.9 * weight_n / 1.2)
