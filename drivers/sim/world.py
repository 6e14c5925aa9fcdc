"""The simulated world: the library, its books and the robot, stepped by the executive's clock.

`SimWorld.step_to(now_s)` advances everything to clock time ``now_s`` in steps of at most
``settings.step_s``: the base drives, the arm tracks its goal (a step that would push a
finger through something that cannot give way is refused and the goal fails), the books
give way to the fingers (`drivers.sim.contact`), the gripper opens or closes
(`drivers.sim.grip`), a held book moves with the hand and slips out when its grasp cannot
carry it off the board, and a dropped book lies on the floor for good. `truth()` tells
tests and benchmarks what really happened.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bookbot_bt.library import LibraryMap, Shelf
from drivers.interfaces import Pose2D
from drivers.sim.arm import SimArm, Waver
from drivers.sim.base import SimBase
from drivers.sim.books import Place, SimBook, board_books
from drivers.sim.contact import PlateSamples, choose_push, inside, overlap_y, plate_samples, tilted
from drivers.sim.geometry import FloatArray, frozen, invert, lean_of, transform
from drivers.sim.grip import GripResult, carries, close_on
from drivers.sim.gripper import SimGripper
from drivers.sim.hand import HandModel, HandPoses
from drivers.sim.settings import SimSettings
from drivers.sim.truth import BookTruth, WorldTruth, book_truth

#: How far outside its front edge a shelf still counts as the hand's workplace, m.
NEAR_SHELF_M = 0.15
#: How many times the books may give way to the plates within one step.
MAX_PUSH_ROUNDS = 4
#: Far from every shelf the world steps this long at once, s.
QUIET_STEP_S = 0.05
#: "Far": the fingertips are at least this far from every shelf, m.
QUIET_M = 0.3
#: A held book still rests on the board while its bottom is this close to it, m.
RESTING_M = 0.01


class SimWorld:
    """The library, its books and the robot's devices, in one deterministic state."""

    def __init__(
        self,
        library: LibraryMap,
        settings: SimSettings,
        robot: Any,
        *,
        sensor: Any = None,
        start: Pose2D | None = None,
        start_arm: FloatArray | None = None,
    ) -> None:
        from drivers.sim.camera import SimCamera, SimLaser

        self.library = library
        self.settings = settings
        self.robot = robot
        self.sensor = sensor
        self.now_s = 0.0
        seeds = np.random.SeedSequence(settings.seed).spawn(4)
        self.hand_model = HandModel(robot)
        self.books: dict[str, SimBook] = {}
        self.boards: dict[tuple[str, int], list[SimBook]] = {}
        for shelf in library.shelves.values():
            for board in shelf.boards:
                books = board_books(shelf, board.index, settings)
                self.boards[(shelf.id, board.index)] = books
                for book in books:
                    self.books[book.id] = book
        self.initial = {book.id: frozen(book.T_shelf_book) for book in self.books.values()}
        pose = start if start is not None else self._start_pose()
        self.base = SimBase(self, pose, np.random.default_rng(seeds[0]))
        arm0 = start_arm if start_arm is not None else _home_arm()
        self.arm = SimArm(self, np.asarray(arm0, dtype=np.float64))
        self.waver = Waver(
            np.random.default_rng(seeds[1]), settings.waver_m, settings.waver_period_s
        )
        self.gripper = SimGripper(self, robot.max_gripper_opening_m, settings.gripper_speed_mps)
        self.laser = SimLaser(self)
        self.camera = SimCamera(self, np.random.default_rng(seeds[2]))
        self.held: list[SimBook] = []
        self.grip: GripResult | None = None
        self.grip_clean = False
        self._T_gripper_book: dict[str, FloatArray] = {}
        self._pending: GripResult | None = None
        self.events: list[str] = []
        self._hand: HandPoses | None = None
        self.approach_s = 0.0  # when the fingers last opened: the present approach began
        self.version = 0  # bumped whenever a book moves (the camera's cache key)

    def place_robot(
        self, base: Pose2D, arm: FloatArray | None = None, opening_m: float | None = None
    ) -> None:
        """Put the robot somewhere at once (tests, `bookbot sim render`); goals are dropped.

        The base's belief is set to the truth; nothing is checked for collisions.
        """
        self.base.stop()
        self.base.true_pose = base
        self.base.belief = base
        self.base.path.append((base.x, base.y))
        if arm is not None:
            self.arm.stop()
            self.arm.q = np.array(arm, dtype=np.float64)
        if opening_m is not None:
            self.gripper.stop()
            self.gripper.opening_m = float(opening_m)
        self._hand = None

    def _start_pose(self) -> Pose2D:
        start = self.settings.start
        if isinstance(start, tuple):
            return Pose2D(*start)
        return self.library.pose(start)

    # --- time ----------------------------------------------------------------------
    def step_to(self, now_s: float) -> None:
        """Advance the whole world to clock time ``now_s`` (earlier times are ignored)."""
        while self.now_s < now_s - 1e-12:
            step = QUIET_STEP_S if self._quiet(self.hand()) else self.settings.step_s
            self._substep(min(step, now_s - self.now_s))

    def _quiet(self, hand: HandPoses) -> bool:
        """Whether nothing can touch anything for a while: no book held and the fingertips
        more than ``QUIET_M`` from every shelf (then the world takes longer steps)."""
        if self.held:
            return False
        tips = self._tips(hand)
        for shelf in self.library.shelves.values():
            sx, sy = shelf.to_shelf(float(tips[0]), float(tips[1]))
            dx = max(-NEAR_SHELF_M - sx, 0.0, sx - shelf.depth_m)
            dy = max(abs(sy) - shelf.length_m / 2 - 0.05, 0.0)
            if math.hypot(dx, dy) < QUIET_M:
                return False
        return True

    def _substep(self, dt: float) -> None:
        t = self.now_s + dt
        self.base.step(dt)
        proposal = self.arm.proposal(t, dt)
        opening = self.gripper.opening_m
        hand = self._poses(proposal, opening, t)
        blocked = self._resolve_contacts(hand)
        if blocked:
            if self.arm.status().running:
                self.arm.block(blocked)
                self._log(t, blocked)
            hand = self._poses(self.arm.q, opening, t)
        else:
            self.arm.commit(proposal, t, dt)
        self.now_s = t
        self._hand = hand
        self.gripper.step(dt)
        if self.gripper.opening_m != opening:
            self._hand = None
        self._carry(self.hand())

    def _log(self, t: float, text: str) -> None:
        self.events.append(f"{t:8.3f} s  {text}")

    # --- the hand --------------------------------------------------------------------
    def _poses(self, arm: FloatArray, opening: float, t: float) -> HandPoses:
        return self.hand_model.poses(self.base.true_pose, arm, opening, self.waver.offset(t))

    def hand(self) -> HandPoses:
        """The true poses of the hand's frames now."""
        if self._hand is None:
            self._hand = self._poses(self.arm.q, self.gripper.opening_m, self.now_s)
        return self._hand

    def shelf_at(self, x_m: float, y_m: float, margin_m: float) -> str:
        """The id of a shelf whose footprint grown by ``margin_m`` holds the point, or ""."""
        for shelf in self.library.shelves.values():
            if shelf.contains(x_m, y_m, margin_m):
                return shelf.id
        return ""

    def workplace(self, point_world: FloatArray) -> tuple[Shelf, int] | None:
        """The shelf and board a point of the hand is at (None: in the aisle)."""
        for shelf in self.library.shelves.values():
            sx, sy = shelf.to_shelf(float(point_world[0]), float(point_world[1]))
            if -NEAR_SHELF_M <= sx <= shelf.depth_m and abs(sy) <= shelf.length_m / 2 + 0.05:
                board = shelf.board_at_height(float(point_world[2]) + 0.005)
                return shelf, board.index
        return None

    def _tips(self, hand: HandPoses) -> FloatArray:
        """The middle between the two fingertips, world frame."""
        half = 0.5 * self.hand_model.geometry.length_m
        left = hand.plate_left[:3, 3] + half * hand.plate_left[:3, 0]
        right = hand.plate_right[:3, 3] + half * hand.plate_right[:3, 0]
        out: FloatArray = 0.5 * (left + right)
        return out

    def _plates(
        self, hand: HandPoses, T_world_shelf: FloatArray, inner_step_m: float | None = None
    ) -> tuple[PlateSamples, PlateSamples]:
        g = self.hand_model.geometry
        T_shelf_world = invert(T_world_shelf)
        left = plate_samples(
            "finger_left",
            T_shelf_world @ hand.plate_left,
            g.length_m,
            g.width_m,
            g.thickness_m,
            -1.0,
            inner_step_m,
        )
        right = plate_samples(
            "finger_right",
            T_shelf_world @ hand.plate_right,
            g.length_m,
            g.width_m,
            g.thickness_m,
            1.0,
            inner_step_m,
        )
        return left, right

    # --- fingers against books ---------------------------------------------------------
    def _resolve_contacts(self, hand: HandPoses) -> str:
        """Let books give way to the plates at ``hand``; a reason when something cannot."""
        where = self.workplace(self._tips(hand))
        if where is None:
            return ""
        shelf, board = where
        T_world_shelf = shelf.T_world_shelf(board)
        left, right = self._plates(hand, T_world_shelf)
        here = shelf.board(board).height_m
        slab = self.library.board_thickness_m
        for plate in (left, right):
            p = plate.points
            in_shelf = (p[:, 0] > 0.0) & (np.abs(p[:, 1]) < shelf.length_m / 2)
            for other in shelf.boards:
                top = other.height_m - here
                if np.any(in_shelf & (p[:, 2] < top) & (p[:, 2] > top - slab)):
                    return f"{plate.name} stalled on board {other.index} of {shelf.id}"
            if np.any(in_shelf & (p[:, 0] > shelf.depth_m)):
                return f"{plate.name} stalled on the back wall of {shelf.id}"
        every = np.concatenate([left.points, right.points])
        low, high = every.min(axis=0), every.max(axis=0)
        books = [
            b
            for b in self.boards[(shelf.id, board)]
            if b.place is Place.SHELF and _near(b, low, high)
        ]
        if not books:
            return ""
        for _ in range(MAX_PUSH_ROUNDS):
            moved = False
            for plate in (left, right):
                for book in books:
                    local = inside(book, plate.points)
                    if not len(local):
                        continue
                    push = choose_push(
                        book,
                        local,
                        wedge_m=self.settings.wedge_m,
                        tilt_m=self.settings.tilt_m,
                        shelf_depth_m=shelf.depth_m,
                    )
                    reason = self._apply(push, book, books, shelf, board)
                    if reason:
                        return f"{plate.name}: {reason}"
                    moved = True
            if not moved:
                return ""
        return f"fingers wedged between the books of {shelf.id}/{board}"

    def _apply(
        self, push: Any, book: SimBook, books: list[SimBook], shelf: Shelf, board: int
    ) -> str:
        if push.kind == "stall":
            return str(push.reason)
        before = book.T_shelf_book
        if push.kind == "aside":
            reason = self._slide(book, push.amount, books, shelf)
            if reason:
                return reason
        elif push.kind == "tilt":
            T = tilted(book, push.amount)
            if abs(lean_of(T)) > math.radians(30.0):
                return f"stalled on book {book.id} (it cannot tip further)"
            self._set_pose(book, T, shelf, board)
            book.tipped_s = self.now_s
        else:
            T = np.array(book.T_shelf_book)
            T[0, 3] += push.amount
            self._set_pose(book, T, shelf, board)
        book.moved_m += float(np.linalg.norm(book.T_shelf_book[:3, 3] - before[:3, 3]))
        if push.kind == "tilt":
            note = f"tilt {book.id} by {math.degrees(push.amount):.1f} deg"
        else:
            note = f"{push.kind} {book.id} by {push.amount * 1e3:.1f} mm"
        if not book.history or book.history[-1].split(" by ")[0] != note.split(" by ")[0]:
            self._log(self.now_s, f"finger pushes: {note}")
        book.history.append(note)
        return ""

    def _slide(self, book: SimBook, dy: float, books: list[SimBook], shelf: Shelf) -> str:
        """Slide ``book`` sideways by ``dy`` and push the books it meets along (a chain)."""
        direction = 1.0 if dy > 0 else -1.0
        order = sorted(books, key=lambda b: -float(b.T_shelf_book[1, 3]))
        i = order.index(book)
        chain = order[i::-1] if direction > 0 else order[i:]
        board = book.board
        amount = dy
        pusher = book
        T = np.array(pusher.T_shelf_book)
        T[1, 3] += amount
        self._set_pose(pusher, T, shelf, board)
        for other in chain[1:]:
            need = overlap_y(pusher, other, direction)
            if need <= 0.0:
                break
            T = np.array(other.T_shelf_book)
            T[1, 3] += direction * need
            self._set_pose(other, T, shelf, board)
            pusher = other
        edge = pusher.section()[:, 0]
        if edge.max() > shelf.length_m / 2 + 1e-6 or edge.min() < -shelf.length_m / 2 - 1e-6:
            return f"stalled on book {book.id} (the row is pressed against the side panel)"
        return ""

    def _set_pose(self, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None:
        book.T_shelf_book = frozen(T)
        book.T_world_book = frozen(shelf.T_world_shelf(board) @ book.T_shelf_book)
        self.version += 1

    # --- grasping ----------------------------------------------------------------------
    def contact_width(self, opening_m: float) -> float | None:
        """The opening at which closing fingers would touch books now (None: nothing)."""
        hand = self.hand()
        where = self.workplace(self._tips(hand))
        self._pending = None
        if where is None:
            return None
        shelf, board = where
        left, right = self._plates(hand, shelf.T_world_shelf(board), inner_step_m=0.002)
        books = [b for b in self.boards[(shelf.id, board)] if b.place is Place.SHELF]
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
        hand = self.hand()
        shift = 0.5 * (result.travel_left_m - result.travel_right_m)
        g = hand["gripper"]
        T_gripper_world = invert(g)
        self.held = list(result.books)
        self.grip = result
        tipped = [b.id for b in result.books if b.tipped_s >= self.approach_s]
        self.grip_clean = (
            result.clean(self.settings.min_patch_m2)
            and not tipped
            and carries(sum(b.mass_kg for b in result.books), force_n, self.settings.friction)
        )
        self._T_gripper_book = {}
        for book in result.books:
            shelf = self.library.shelf(book.shelf)
            # the first finger to touch slides the books until the second one touches
            T = np.array(book.T_shelf_book)
            inward_left = invert(shelf.T_world_shelf(book.board))[:3, :3] @ (-g[:3, 2])
            T[:3, 3] += inward_left * shift
            self._set_pose(book, T, shelf, book.board)
            book.place = Place.GRIPPER
            self._T_gripper_book[book.id] = T_gripper_world @ book.T_world_book
        names = ", ".join(b.id for b in result.books)
        kind = "clean" if self.grip_clean else "off-centre"
        self._log(
            self.now_s,
            f"grasp {kind} on {names}: width {result.width_m * 1e3:.1f} mm, patches"
            f" {result.patch_left_m2 * 1e6:.0f}/{result.patch_right_m2 * 1e6:.0f} mm2",
        )
        return True

    def _carry(self, hand: HandPoses) -> None:
        """Move the held books with the hand; an off-centre grasp loses them off the board."""
        if not self.held:
            return
        g = hand["gripper"]
        unsupported = False
        for book in self.held:
            shelf = self.library.shelf(book.shelf)
            T_world = g @ self._T_gripper_book[book.id]
            T_shelf = invert(shelf.T_world_shelf(book.board)) @ T_world
            book.T_shelf_book = frozen(T_shelf)
            book.T_world_book = frozen(T_world)
            if not _resting(book, shelf):
                unsupported = True
        self.version += 1
        if unsupported and not self.grip_clean:
            names = ", ".join(b.id for b in self.held)
            self._log(self.now_s, f"{names} slipped out of the fingers")
            for book in self.held:
                self._drop(book)
            self.held = []
            self.grip = None
            self.gripper.lost_grip()

    def release(self) -> None:
        """The fingers open: a book over its board stays there, any other falls."""
        for book in self.held:
            shelf = self.library.shelf(book.shelf)
            if _resting(book, shelf):
                T = np.array(book.T_shelf_book)
                T[2, 3] = 0.0
                self._set_pose(book, T, shelf, book.board)
                book.place = Place.SHELF
                self._log(self.now_s, f"released {book.id} on {book.shelf}/{book.board}")
            else:
                self._log(self.now_s, f"released {book.id} in the air")
                self._drop(book)
        self.held = []
        self.grip = None

    def _drop(self, book: SimBook) -> None:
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
        self.version += 1
        self._log(self.now_s, f"{book.id} fell to the floor")

    # --- ground truth ----------------------------------------------------------------
    def truth(self) -> WorldTruth:
        """What is really where, for tests and benchmarks."""
        books: dict[str, BookTruth] = {
            book_id: book_truth(book, self.initial[book_id]) for book_id, book in self.books.items()
        }
        return WorldTruth(
            time_s=self.now_s,
            base_pose=self.base.true_pose,
            base_belief=self.base.belief,
            books=books,
            in_gripper=tuple(books[b.id] for b in self.held),
            holding=self.gripper.holding(),
            grasp_clean=self.grip_clean if self.held else None,
            on_floor=tuple(b for b in books.values() if b.place == "floor"),
            gripper_width_m=self.gripper.opening_m,
            arm_q=frozen(self.arm.q),
            T_world_camera=self.hand()["camera"],
            events=tuple(self.events),
        )

    def board_books(self, shelf_id: str, board: int) -> list[SimBook]:
        """The books that belong to a board (on it or held from it), left to right now."""
        books = [b for b in self.boards[(shelf_id, board)] if b.place is not Place.FLOOR]
        return sorted(books, key=lambda b: -float(b.T_shelf_book[1, 3]))


def _near(book: SimBook, low: FloatArray, high: FloatArray, margin_m: float = 0.01) -> bool:
    """Whether a book's bounding box comes within ``margin_m`` of the box [low, high]."""
    book_low, book_high = book.bounds()
    return bool(np.all(book_low <= high + margin_m) and np.all(book_high >= low - margin_m))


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


def _home_arm() -> FloatArray:
    from bookbot_bt.kinematics.robot import HOME_ARM

    return np.array(HOME_ARM, dtype=np.float64)
