"""What the fingers hold: closing on books, carrying them, letting go, dropping them.

See `bookbot_bt.drivers.sim.grip` for the closing and the clean/off-centre rule. A held
book moves rigidly with the gripper, except that it slips in the grip rather than enter
the shelf's wood (`bookbot_bt.drivers.sim.carry`); an off-centre grasp loses it once the
board no longer carries it, and any grasp loses it when the hand's acceleration asks more
of the pads' friction than they give (`grip.carries`: the weight and the inertia
together); a book let go away from its board falls to the floor and lies there for good.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.sim import faults, friction
from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.carry import push_out
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen, invert, transform
from bookbot_bt.drivers.sim.grip import GripResult, carries, close_on
from bookbot_bt.drivers.sim.hand import HandPoses
from bookbot_bt.drivers.sim.settle import settle
from bookbot_bt.library import Shelf

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: Leaning books are checked once a held book's back is this close to the board's front, m.
SETTLE_OUT_M = 0.03
#: A held book still rests on the board while its bottom is this close to it, m.
RESTING_M = 0.01
#: The hand's acceleration is measured over steps at least this long, s (the world's
#: steps are 5 to 50 ms; shorter differences would only measure the stepping).
ACCEL_EVERY_S = 0.02
#: A held book's slip in the grip is logged every this much, m.
SLIP_LOG_M = 0.005


class Holding:
    """The books between the fingers and what becomes of them."""

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        self.held: list[SimBook] = []
        self.grip: GripResult | None = None
        self.clean = False
        self._T_gripper_book: dict[str, FloatArray] = {}
        self._pending: GripResult | None = None
        self.force_n = 10.0
        self._settled_s = -1.0
        #: the gripper's recent positions (time, world point), for its acceleration
        self._track: list[tuple[float, FloatArray]] = []
        #: how far each held book has slipped in the grip against the shelf, m
        self._slipped_m: dict[str, float] = {}

    def contact_width(self, opening_m: float) -> float | None:
        """The opening at which closing fingers would touch books now (None: nothing)."""
        hand = self.world.hand()
        where = self.world.workplace(self.world.tips(hand))
        self._pending = None
        if where is None:
            return None
        shelf, board = where
        left, right = self.world.plates(hand, shelf.T_world_shelf(board), inner_step_m=0.002)
        books = [b for b in self.world.boards[(shelf.id, board)] if b.place is Place.SHELF]
        result = close_on(books, left, right, opening_m)
        if not result.books:
            return None
        self._pending = result
        return result.width_m

    def attach(self, force_n: float) -> bool:
        """The fingers stopped on the books found by `contact_width`: hold them."""
        result = self._pending
        self._pending = None
        if result is None:
            return False
        self.force_n = force_n
        hand = self.world.hand()
        shift = 0.5 * (result.travel_left_m - result.travel_right_m)
        g = hand["gripper"]
        T_gripper_world = invert(g)
        self.held = faults.at_attach(self.world, list(result.books), self.world.gripper.opening_m)
        swapped = [b for b in self.held if b not in result.books]
        if swapped and len(self.held) == len(result.books):
            self.world.gripper.opening_m = sum(b.thickness_m for b in self.held)
        self.grip = result
        # the books the pads squeeze (a stack fault's neighbour hangs on the target's
        # cover, after them): a finger that tipped one of those spoils the grasp
        squeezed = self.held[: len(result.books)]
        tipped = [b.id for b in squeezed if b.tipped_s >= self.world.approach_s]
        self.clean = (
            result.clean(self.world.settings.min_patch_m2)
            and not tipped
            and carries(sum(b.mass_kg for b in self.held), force_n, self.world.settings.friction)
        )
        self._T_gripper_book = {}
        self._track = []
        self._slipped_m = {}
        for book in self.held:
            shelf = self.world.library.shelf(book.shelf)
            # the first finger to touch slides the books until the second one touches
            T = np.array(book.T_shelf_book)
            inward_left = invert(shelf.T_world_shelf(book.board))[:3, :3] @ (-g[:3, 2])
            T[:3, 3] += inward_left * shift
            self.world.set_pose(book, T, shelf, book.board)
            book.place = Place.GRIPPER
            self._T_gripper_book[book.id] = T_gripper_world @ book.T_world_book
        names = ", ".join(b.id for b in self.held)
        kind = "clean" if self.clean else "off-centre"
        self.world.log(
            self.world.now_s,
            f"grasp {kind} on {names}: width {result.width_m * 1e3:.1f} mm, patches"
            f" {result.patch_left_m2 * 1e6:.0f}/{result.patch_right_m2 * 1e6:.0f} mm2",
        )
        return True

    def carry(self, hand: HandPoses) -> None:
        """Move the held books with the hand; an off-centre grasp loses them off the board."""
        if not self.held:
            return
        g = hand["gripper"]
        unsupported = False
        dx: dict[str, float] = {}
        resting = False
        for book in self.held:
            shelf = self.world.library.shelf(book.shelf)
            T_world = g @ self._T_gripper_book[book.id]
            T_shelf = invert(shelf.T_world_shelf(book.board)) @ T_world
            shift = push_out(book, T_shelf, shelf, book.board)
            if np.any(shift != 0.0):  # pressed into the wood: it slips in the fingers
                T_shelf[:3, 3] += shift
                T_world = shelf.T_world_shelf(book.board) @ T_shelf
                self._T_gripper_book[book.id] = invert(g) @ T_world
                self._note_slip(book, shift)
            dx[book.id] = float(T_shelf[0, 3] - book.T_shelf_book[0, 3])
            book.T_shelf_book = frozen(T_shelf)
            book.T_world_book = frozen(T_world)
            if not _resting(book, shelf):
                unsupported = True
            else:
                resting = True
        self.world.version += 1
        if not friction.pull(self.world, self.held, dx, self.force_n) and resting:
            self._slip_off()
            return
        if not resting and self._thrown(g[:3, 3]):
            return
        self._settle()
        if faults.in_carry(self.world):
            unsupported, self.clean = True, False
        if unsupported and not self.clean:
            names = ", ".join(b.id for b in self.held)
            self.world.log(self.world.now_s, f"{names} slipped out of the fingers")
            boards = {(b.shelf, b.board) for b in self.held}
            for book in self.held:
                self.drop(book)
            self.held = []
            self.grip = None
            self.world.gripper.lost_grip()
            for key in boards:
                settle(self.world, *key)

    def _note_slip(self, book: SimBook, shift: FloatArray) -> None:
        """Log a held book's slip in the grip against the shelf (once per 5 mm)."""
        before = self._slipped_m.get(book.id, 0.0)
        total = before + float(np.linalg.norm(shift))
        self._slipped_m[book.id] = total
        if int(total / SLIP_LOG_M) > int(before / SLIP_LOG_M):
            self.world.log(
                self.world.now_s,
                f"{book.id} slipped {total * 1e3:.0f} mm in the fingers against the shelf",
            )

    def _thrown(self, point: FloatArray) -> bool:
        """Whether the hand's acceleration now throws the held books out of the grasp
        (`grip.carries` with the inertial load); if so they fall."""
        now = self.world.now_s
        if self._track and now - self._track[-1][0] < ACCEL_EVERY_S:
            return False
        self._track = [*self._track[-2:], (now, np.array(point))]
        if len(self._track) < 3:
            return False
        (t0, p0), (t1, p1), (t2, p2) = self._track
        if min(t1 - t0, t2 - t1) < 1e-6:
            return False
        accel = ((p2 - p1) / (t2 - t1) - (p1 - p0) / (t1 - t0)) / (0.5 * (t2 - t0))
        mass = sum(b.mass_kg for b in self.held)
        if carries(mass, self.force_n, self.world.settings.friction, accel):
            return False
        names = ", ".join(b.id for b in self.held)
        self.world.log(
            now,
            f"{names} thrown out of the fingers: the hand accelerates at"
            f" {float(np.linalg.norm(accel)):.1f} m/s^2",
        )
        boards = {(b.shelf, b.board) for b in self.held}
        for book in self.held:
            self.drop(book)
        self.held = []
        self.grip = None
        self.clean = False
        self.world.gripper.lost_grip()
        for key in boards:
            settle(self.world, *key)
        return True

    def _settle(self, every_s: float = 0.02) -> None:
        """Let leaning books whose prop moved away fall (at most every ``every_s``, and
        only once a held book is nearly out of the row's depth: until then it props)."""
        if self.world.now_s - self._settled_s < every_s:
            return
        out = [b for b in self.held if float(b.bounds()[1][0]) < SETTLE_OUT_M]
        if not out:
            return
        self._settled_s = self.world.now_s
        for key in {(b.shelf, b.board) for b in out}:
            near = [float(b.T_shelf_book[1, 3]) for b in out if (b.shelf, b.board) == key]
            settle(self.world, *key, near_y_m=near)

    def _slip_off(self) -> None:
        """The drag and the weight beat the grasp: the fingers slide off the books."""
        names = ", ".join(b.id for b in self.held)
        self.world.log(self.world.now_s, f"the fingers slid off {names} (drag beat the grasp)")
        self.clean = False
        self.release()
        self.world.gripper.lost_grip()

    def release(self) -> None:
        """The fingers open: a book over its board stays there, any other falls."""
        for book in self.held:
            shelf = self.world.library.shelf(book.shelf)
            if _resting(book, shelf):
                T = np.array(book.T_shelf_book)
                T[2, 3] = 0.0
                self.world.set_pose(book, T, shelf, book.board)
                book.place = Place.SHELF
                self.world.log(self.world.now_s, f"released {book.id} on {book.shelf}/{book.board}")
            else:
                self.world.log(self.world.now_s, f"released {book.id} in the air")
                self.drop(book)
        boards = {(b.shelf, b.board) for b in self.held}
        self.held = []
        self.grip = None
        for key in boards:
            settle(self.world, *key)

    def drop(self, book: SimBook) -> None:
        """The book falls to the floor below its centre and lies there on its side."""
        T = book.T_world_book
        centre = T @ np.array([book.depth_m / 2, 0.0, book.height_m / 2, 1.0])
        x_axis = T[:3, 0].copy()
        x_axis[2] = 0.0
        heading = math.atan2(x_axis[1], x_axis[0]) if np.linalg.norm(x_axis) > 1e-6 else 0.0
        c, s = math.cos(heading), math.sin(heading)
        R = np.array([[c, 0.0, s], [s, 0.0, -c], [0.0, 1.0, 0.0]])
        origin = np.array([centre[0], centre[1], book.thickness_m / 2])
        origin -= R @ np.array([book.depth_m / 2, 0.0, book.height_m / 2]) * np.array([1, 1, 0])
        book.T_world_book = frozen(transform(R, origin))
        book.place = Place.FLOOR
        self.world.version += 1
        self.world.log(self.world.now_s, f"{book.id} fell to the floor")


def _resting(book: SimBook, shelf: Shelf) -> bool:
    """Whether a book still rests on its board (centre over it, bottom on it)."""
    T = book.T_shelf_book
    centre = T @ np.array([book.depth_m / 2, 0.0, book.height_m / 2, 1.0])
    corners = np.array(
        [
            [x, y, 0.0, 1.0]
            for x in (0.0, book.depth_m)
            for y in (-book.thickness_m / 2, book.thickness_m / 2)
        ]
    )
    lowest = float(np.min((T @ corners.T)[2]))
    over = 0.0 <= centre[0] <= shelf.depth_m and abs(centre[1]) <= shelf.length_m / 2
    return bool(over and lowest <= RESTING_M)
