"""Injected faults: each fires once, on the grasp of the named book, as documented."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.faults import STACK_DEPTH_M, STACK_SEAM_M, neighbours, stacked
from tests.sim.conftest import GraspRig, WorldFactory


def _free_target(rig: GraspRig) -> SimBook:
    """An upright book near the middle with room on both sides for the fingers."""
    for book in rig.upright_books():
        near = neighbours(rig.world, book)
        if abs(float(book.T_shelf_book[1, 3])) < 0.3 and near and near[0][0] > 0.004:
            return book
    raise AssertionError("no free target on this board")


def _stuck_target(rig: GraspRig) -> tuple[SimBook, SimBook, float]:
    """An upright book near the middle with one neighbour touching it (the one a stack
    fault brings out) and room for a finger on its other side; and the sideways offset
    (m) that puts the fingers' clearance on the open side, so that the plate between the
    book and the touching neighbour only wedges in."""
    for book in rig.upright_books():
        near = neighbours(rig.world, book)
        if abs(float(book.T_shelf_book[1, 3])) > 0.3 or len(near) < 2:
            continue
        (seam, stuck), (open_m, _) = near
        if seam < 1e-4 and open_m > 0.006 and stacked(book, near, rig.world.initial) is stuck:
            toward = 1.0 if stuck.T_shelf_book[1, 3] < book.T_shelf_book[1, 3] else -1.0
            return book, stuck, 0.0015 * toward
    raise AssertionError("no book with one touching neighbour on this board")


def _world_with_fault(
    make_world: WorldFactory, kind: str, pick: Any = _free_target
) -> tuple[GraspRig, SimBook]:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    found = pick(rig)
    book = found[0] if isinstance(found, tuple) else found
    fault_world = make_world(seed=0, waver_mm=0.0, fault={"kind": kind, "book": book.id})
    rig = GraspRig(fault_world, "A1", 1)
    return rig, fault_world.books[book.id]


def test_without_a_fault_the_target_alone_comes_out(make_world: WorldFactory) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _free_target(rig)
    rig.attempt(book)
    assert [b.id for b in world.truth().in_gripper] == [book.id]
    assert world.fault_fired == ""


def test_a_stack_fault_brings_the_neighbour_out_stuck_to_the_target(
    make_world: WorldFactory,
) -> None:
    rig, book = _world_with_fault(make_world, "stack", _stuck_target)
    _, other, offset_m = _stuck_target(rig)
    rig.attempt(book, offset_m=offset_m)
    truth = rig.world.truth()
    assert {b.id for b in truth.in_gripper} == {book.id, other.id}
    assert truth.grasp_clean
    assert truth.book(other.id).T_shelf_book[0, 3] < -0.1  # out of the shelf with it
    assert rig.world.gripper.width() == pytest.approx(book.thickness_m, abs=5e-4)
    assert "stack" in rig.world.fault_fired


def test_a_stack_fault_fires_only_with_a_neighbour_that_touches_the_book(
    make_world: WorldFactory,
) -> None:
    rig, book = _world_with_fault(make_world, "stack")  # both seams wider than 4 mm
    assert all(seam > STACK_SEAM_M for seam, _ in neighbours(rig.world, book))
    rig.attempt(book)
    truth = rig.world.truth()
    assert [b.id for b in truth.in_gripper] == [book.id]
    assert rig.world.fault_fired == ""


def test_a_neighbour_pushed_back_into_the_shelf_is_not_stuck(make_world: WorldFactory) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book, stuck, _ = _stuck_target(rig)
    near = neighbours(world, book)
    assert stacked(book, near, world.initial) is stuck
    T = np.array(stuck.T_shelf_book)
    T[0, 3] += STACK_DEPTH_M + 0.04  # a finger on its top dragged it 60 mm back
    world.set_pose(stuck, T, rig.shelf, rig.board)
    assert stacked(book, neighbours(world, book), world.initial) is not stuck


def test_a_neighbour_fault_leaves_the_target_and_holds_the_neighbour(
    make_world: WorldFactory,
) -> None:
    rig, book = _world_with_fault(make_world, "neighbour")
    rig.attempt(book, margin_m=0.03)
    truth = rig.world.truth()
    held = [b.id for b in truth.in_gripper]
    assert len(held) == 1 and held[0] != book.id
    assert truth.book(book.id).place == "shelf"
    assert rig.world.gripper.width() == pytest.approx(truth.book(held[0]).thickness_m)


def test_a_drop_fault_drops_the_book_once_it_is_clear_of_the_board(
    make_world: WorldFactory,
) -> None:
    rig, book = _world_with_fault(make_world, "drop")
    rig.attempt(book)
    truth = rig.world.truth()
    assert truth.in_gripper == ()
    assert truth.book(book.id).place == "floor"
    assert not rig.world.gripper.holding()
    assert any(kind == "fault" for _, kind, _ in rig.world.timeline)
