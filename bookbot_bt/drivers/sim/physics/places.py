"""The physics world's books: who touches whom, what is held, where each book is now.

Functions of `drivers.sim.physics.world.PhysicsWorld` (its methods call them): MuJoCo's
contacts are read into `contacts.ContactSets` once per step; the books' poses and places
(shelf, gripper, floor) are copied from the model every few steps and their changes
logged; `truth()` gives them in the geometric world's shape.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen, invert
from bookbot_bt.drivers.sim.physics import scene
from bookbot_bt.drivers.sim.physics.contacts import ContactSets, contact_sets
from bookbot_bt.drivers.sim.truth import BookTruth, WorldTruth, book_truth
from bookbot_bt.library import Shelf

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.physics.world import PhysicsWorld


def contacts(world: PhysicsWorld) -> ContactSets:
    """The present contacts' sets; while the fingers squeeze, a book that was held and
    still touches a pad stays held (one pad's contact may flicker for a step)."""
    if world._contacts is None:
        sets = contact_sets(
            world.model, world.data, world._book_set, world._left, world._right, world._floor
        )
        if not sets.held and world._in_hand and world.gripper.holding():
            kept = world._in_hand & (sets.left | sets.right)
            sets = dataclasses.replace(sets, held=kept)
        world._contacts = sets
    return world._contacts


def held_ids(world: PhysicsWorld) -> frozenset[int]:
    return world.contacts().held


def held(world: PhysicsWorld) -> list[SimBook]:
    """The books between the fingers."""
    world._sync()
    return [world._book_of[b] for b in sorted(world.held_ids())]


def sync(world: PhysicsWorld, *, force: bool = False) -> None:
    """Copy the moved books' poses and the places from the model (once per step)."""
    if world._synced == world.steps and not force:
        return
    world._synced = world.steps
    d = world.data
    contacts = world.contacts()
    positions = d.xpos[world._book_ids]
    rotations = d.xmat[world._book_ids]
    if force or world._poses is None:
        moved = np.ones(len(world._book_ids), dtype=bool)
    else:
        moved = np.any(np.abs(positions - world._poses[0]) > 1e-9, axis=1) | np.any(
            np.abs(rotations - world._poses[1]) > 1e-9, axis=1
        )
    world._poses = (positions.copy(), rotations.copy())
    check = {int(k) for k in np.flatnonzero(moved)}
    check |= {world._order[b] for b in contacts.held | contacts.floor | world._in_hand}
    world._in_hand = contacts.held
    for k in sorted(check):
        body = world._book_ids[k]
        book = world._book_of[body]
        if moved[k]:
            T = np.eye(4)
            T[:3, :3] = rotations[k].reshape(3, 3)
            T[:3, 3] = positions[k]
            shelf = world.library.shelf(book.shelf)
            book.T_world_book = frozen(T)
            book.T_shelf_book = frozen(invert(shelf.T_world_shelf(book.board)) @ T)
        place = _place_of(world, book, body, contacts)
        if place is not book.place:
            world.log(world.now_s, f"{book.id}: {book.place.value} -> {place.value}")
            book.place = place
    if np.any(moved):
        world.version += 1


def set_pose(world: PhysicsWorld, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None:
    """Put a book of a board at ``T`` (shelf frame) at once, at rest (injected faults)."""
    T_world = shelf.T_world_shelf(board) @ T
    joint = world.model.body(scene.book_body_name(book.id)).jntadr[0]
    q, v = world.model.jnt_qposadr[joint], world.model.jnt_dofadr[joint]
    world.data.qpos[q : q + 3] = T_world[:3, 3]
    world.data.qpos[q + 3 : q + 7] = scene.quat_of(T_world[:3, :3])
    world.data.qvel[v : v + 6] = 0.0
    mujoco.mj_forward(world.model, world.data)
    book.T_shelf_book = frozen(T)
    book.T_world_book = frozen(T_world)
    world._hand = None
    world._contacts = None
    world.version += 1


def _place_of(world: PhysicsWorld, book: SimBook, body: int, contacts: ContactSets) -> Place:
    """On the floor (once it touched it, for good), held, on a shelf, or else loose in
    the aisle (falling, or lying on the robot), which counts as the floor."""
    if book.id in world._fallen or body in contacts.floor:
        world._fallen.add(book.id)
        return Place.FLOOR
    if body in contacts.held:
        return Place.GRIPPER
    x, y = float(world.data.xipos[body][0]), float(world.data.xipos[body][1])
    return Place.SHELF if world.shelf_at(x, y, 0.0) else Place.FLOOR


def board_books(world: PhysicsWorld, shelf_id: str, board: int) -> list[SimBook]:
    """The books that belong to a board (on it or held from it), left to right now."""
    world._sync()
    books = [b for b in world.boards[(shelf_id, board)] if b.place is not Place.FLOOR]
    return sorted(books, key=lambda b: -float(b.T_shelf_book[1, 3]))


def truth(world: PhysicsWorld) -> WorldTruth:
    """What is really where, for tests and benchmarks (the geometric world's shape)."""
    world._sync()
    books: dict[str, BookTruth] = {
        book_id: book_truth(book, world.initial[book_id]) for book_id, book in world.books.items()
    }
    contacts = world.contacts()
    held = [world._book_of[b] for b in sorted(contacts.held)]
    clean = bool(held) and contacts.held <= contacts.pinched | contacts.left | contacts.right
    return WorldTruth(
        time_s=world.now_s,
        base_pose=world.base.true_pose,
        base_belief=world.base.belief,
        books=books,
        in_gripper=tuple(books[b.id] for b in held),
        holding=world.gripper.holding(),
        grasp_clean=(clean and not contacts.touching) if held else None,
        on_floor=tuple(b for b in books.values() if b.place == "floor"),
        gripper_width_m=world.opening_m(),
        arm_q=frozen(world.arm_qpos()),
        T_world_camera=world.hand()["camera"],
        events=tuple(world.events),
    )
