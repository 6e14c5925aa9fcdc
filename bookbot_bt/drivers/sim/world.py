"""The simulated world: the library, its books and the robot, stepped by the executive's clock.

`SimWorld.step_to(now_s)` advances everything to clock time ``now_s`` in steps of at most
``settings.step_s``: the base drives, the arm tracks its goal (a step that would push a
finger through something that cannot give way is refused and the goal fails), the books
give way to the fingers (`bookbot_bt.drivers.sim.contact`), the gripper opens or closes
(`bookbot_bt.drivers.sim.grip`), a held book moves with the hand and slips out when its grasp cannot
carry it off the board, and a dropped book lies on the floor for good. `truth()` tells
tests and benchmarks what really happened.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.arm import SimArm, Waver
from bookbot_bt.drivers.sim.base import SimBase
from bookbot_bt.drivers.sim.books import Place, SimBook, board_books
from bookbot_bt.drivers.sim.calibration import camera_error, offset_library
from bookbot_bt.drivers.sim.common import QUIET_STEP_S, WorldCommon
from bookbot_bt.drivers.sim.contact import PlateSamples, plate_samples
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen, invert
from bookbot_bt.drivers.sim.gripper import SimGripper
from bookbot_bt.drivers.sim.hand import HandModel, HandPoses
from bookbot_bt.drivers.sim.holding import Holding
from bookbot_bt.drivers.sim.pushing import Pushing
from bookbot_bt.drivers.sim.reaction import joint_torques
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.drivers.sim.truth import BookTruth, WorldTruth, book_truth
from bookbot_bt.library import LibraryMap, Shelf


class SimWorld(WorldCommon):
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
        from bookbot_bt.drivers.sim.camera import SimCamera, SimLaser

        calibration = np.random.default_rng([settings.seed, 99])
        self.map = library  # what the robot is told
        self.library = offset_library(library, settings.shelf_offset_m, calibration)
        self.settings = settings
        self.robot = robot
        self.sensor = sensor
        self.now_s = 0.0
        seeds = np.random.SeedSequence(settings.seed).spawn(4)
        self.hand_model = HandModel(robot)
        self.hand_model.camera_error = camera_error(
            settings.camera_offset_m, settings.camera_rot, calibration
        )
        n_arm = len(robot.arm_joint_names)
        #: true joint angle minus what the encoders read (a calibration error), rad
        self.joint_offsets = settings.joint_offset * calibration.uniform(-1.0, 1.0, n_arm)
        self.books: dict[str, SimBook] = {}
        self.boards: dict[tuple[str, int], list[SimBook]] = {}
        for shelf in self.library.shelves.values():
            for board in shelf.boards:
                books = board_books(shelf, board.index, settings)
                self.boards[(shelf.id, board.index)] = books
                for book in books:
                    self.books[book.id] = book
        self.initial = {book.id: frozen(book.T_shelf_book) for book in self.books.values()}
        pose = start if start is not None else self.start_pose()
        self.base = SimBase(self, pose, np.random.default_rng(seeds[0]))
        arm0 = start_arm if start_arm is not None else _home_arm()
        self.arm = SimArm(self, np.asarray(arm0, dtype=np.float64), np.random.default_rng(seeds[3]))
        self.waver = Waver(
            np.random.default_rng(seeds[1]),
            settings.waver_m,
            settings.waver_period_s,
            settings.waver_rot,
        )
        self.gripper = SimGripper(self, robot.max_gripper_opening_m, settings.gripper_speed_mps)
        self.laser = SimLaser(self)
        self.camera = SimCamera(self, np.random.default_rng(seeds[2]))
        self.pushing = Pushing(self)
        self.holding = Holding(self)
        self.events: list[str] = []
        #: (clock time, kind, detail) of what a benchmark charges and judges by: "capture",
        #: "follow", "move", "grasp", "base_goal", "base_done", "fault".
        self.timeline: list[tuple[float, str, str]] = []
        self.fault = settings.fault  # an injected fault (kind, book id), for benchmarks
        self.fault_fired = ""
        self._hand: HandPoses | None = None
        self._cameras: deque[tuple[float, FloatArray]] = deque()
        self.approach_s = 0.0  # when the fingers were last told to open: the present approach began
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
        self._cameras.clear()

    # --- time ----------------------------------------------------------------------
    def step_to(self, now_s: float) -> None:
        """Advance the whole world to clock time ``now_s`` (earlier times are ignored)."""
        while self.now_s < now_s - 1e-12:
            quiet = self.far_from_shelves(self.tips(self.hand()))
            step = QUIET_STEP_S if quiet else self.settings.step_s
            self._substep(min(step, now_s - self.now_s))

    def _substep(self, dt: float) -> None:
        t = self.now_s + dt
        self.base.step(dt)
        proposal = self.arm.proposal(t, dt)
        opening = self.gripper.opening_m
        hand = self._poses(proposal, opening, t)
        blocked = self.pushing.resolve(hand)
        reactions = self.pushing.reactions
        self.arm.contact_n_m = (
            joint_torques(self.robot, hand.q, reactions)
            if reactions and not blocked
            else np.zeros(len(self.arm.joint_names))
        )
        if blocked:
            if self.arm.status().running:
                if self.arm.blocked_since is None:
                    self.log(t, blocked)
                self.arm.block(blocked, t, dt)
            hand = self._poses(self.arm.q, opening, t)
        else:
            self.arm.commit(proposal, t, dt)
        self.now_s = t
        self._hand = hand
        self.remember_camera(hand["camera"])
        self.gripper.step(dt)
        if self.gripper.opening_m != opening:
            self._hand = None
        self.holding.carry(self.hand())

    # --- the hand --------------------------------------------------------------------
    def _poses(self, arm: FloatArray, opening: float, t: float) -> HandPoses:
        return self.hand_model.poses(
            self.base.true_pose,
            arm + self.joint_offsets,
            opening,
            self.waver.offset(t),
            self.waver.rotation(t),
        )

    def hand(self) -> HandPoses:
        """The true poses of the hand's frames now."""
        if self._hand is None:
            self._hand = self._poses(self.arm.q, self.gripper.opening_m, self.now_s)
        return self._hand

    def plates(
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

    def set_pose(self, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None:
        """Move a book of a board to ``T`` (shelf frame) and keep its world pose in step."""
        book.T_shelf_book = frozen(T)
        book.T_world_book = frozen(shelf.T_world_shelf(board) @ book.T_shelf_book)
        self.version += 1

    # --- the fingers (the gripper calls these) -----------------------------------------
    @property
    def held(self) -> list[SimBook]:
        """The books between the fingers."""
        return self.holding.held

    def contact_width(self, opening_m: float) -> float | None:
        """The opening at which closing fingers would touch books now (None: nothing)."""
        return self.holding.contact_width(opening_m)

    def attach(self, force_n: float) -> bool:
        """The fingers stopped on the books `contact_width` found: hold them."""
        return self.holding.attach(force_n)

    def release(self) -> None:
        """The fingers open: a book over its board stays there, any other falls."""
        self.holding.release()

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
            grasp_clean=self.holding.clean if self.held else None,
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


def _home_arm() -> FloatArray:
    from bookbot_bt.kinematics.robot import HOME_ARM

    return np.array(HOME_ARM, dtype=np.float64)
