"""A held book pressed into the shelf slips in the fingers instead of passing through."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.sim.books import SimBook, place_books
from bookbot_bt.drivers.sim.carry import box_points, push_out
from bookbot_bt.drivers.sim.geometry import book_pose
from bookbot_bt.library import BookSpec, LibraryMap
from tests.sim.conftest import GraspRig, WorldFactory, run
from tests.sim.test_grasp import _pick


def _book(library: LibraryMap) -> SimBook:
    """A 30 mm, 0.25 m high book of shelf A1's board 1."""
    spec = BookSpec(0.03, 0.25, 0.2, 0.3, 0.0, 0.0, 0.0)
    return place_books([spec], library.shelf("A1"), 1, 0)[0]


def test_a_box_in_the_wood_is_pushed_out_of_it_and_a_clear_one_not(library: LibraryMap) -> None:
    book = _book(library)
    shelf = library.shelf("A1")
    clearance = shelf.board(1).clearance_m
    at = book_pose(0.02, 0.0, 0.0, 0.03)  # upright on the board, 2 cm in
    assert np.all(push_out(book, at, shelf, 1) == 0.0)
    sunk = at.copy()
    sunk[2, 3] -= 0.01  # 1 cm into its own board
    assert push_out(book, sunk, shelf, 1) == pytest.approx([0.0, 0.0, 0.01])
    high = at.copy()
    high[2, 3] += clearance - 0.25 + 0.008  # its top 8 mm into the board above
    assert push_out(book, high, shelf, 1) == pytest.approx([0.0, 0.0, -0.008])
    panel = at.copy()
    panel[1, 3] = shelf.length_m / 2 - 0.015 + 0.005  # 5 mm into the left panel
    assert push_out(book, panel, shelf, 1) == pytest.approx([0.0, -0.005, 0.0], abs=1e-9)
    aisle = sunk.copy()
    aisle[0, 3] = -0.3  # in front of the shelf: nothing to meet
    assert np.all(push_out(book, aisle, shelf, 1) == 0.0)
    assert len(box_points(book, at)) == 27


def test_a_held_book_pressed_down_slips_in_the_grip_and_stays_on_the_board(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    y, x, top = float(book.T_shelf_book[1, 3]), book.spine_x_m + 0.02, book.height_m
    world.gripper.open_to(book.thickness_m + 0.003)
    run(world, 3.0, world.gripper)
    world.place_robot(world.base.true_pose, rig.solve(x, y, top + 0.03))
    world.arm.follow(rig.line([(x, y, top + 0.03 - 0.08 * k / 8) for k in range(1, 9)]))
    run(world, 10.0, world.arm)
    world.gripper.grasp()
    run(world, 3.0, world.gripper)
    assert [b.id for b in world.held] == [book.id]
    # the hand goes on down 2 cm: the board stops the book, which slides up between the pads
    world.arm.follow(rig.line([(x, y, top - 0.05 - 0.0025 * k) for k in range(1, 9)]))
    run(world, 10.0, world.arm)
    lowest = float(box_points(book, book.T_shelf_book)[:, 2].min())
    assert lowest > -0.003
    assert any(f"{book.id} slipped" in event for event in world.events)
    assert [b.id for b in world.held] == [book.id]  # still held
