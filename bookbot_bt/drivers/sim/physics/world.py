"""The physics world: the same library, books and robot as the geometric one, MuJoCo deciding.

`PhysicsWorld` has the geometric world's (`drivers.sim.world.SimWorld`) face: the five
devices (`base`, `arm`, `gripper`, `camera`, `laser`), `step_to(now_s)`, `hand()`,
`board_books()`, `place_robot()` and `truth()`, so the sim drivers, every skill and every
tree run on it unchanged. Inside, one MuJoCo model (`drivers.sim.physics.scene`) holds the
shelves, the generated books as free bodies and the robot; each step of
`materials.TIMESTEP_S` the base's pose is set (kinematic), the arm's and fingers' servo
goals are written, MuJoCo integrates, and the goals' statuses are read back.

Made from the seed exactly as the geometric world (the same books, the same base noise,
wavering and camera noise), then left to settle with the robot at its start before time 0:
books the geometric placement left where they cannot stand (a book leaning on one that it
topples) move then, and the settling is logged as the first events. Resting books fall
asleep (MuJoCo's island sleeping) and cost nothing until something touches them; while no
book is awake, nothing is held and the fingers are far from every shelf, the robot moves
kinematically in long steps, as the geometric world does.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from typing import Any, cast

import mujoco
import numpy as np

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.arm import Waver
from bookbot_bt.drivers.sim.base import SimBase
from bookbot_bt.drivers.sim.books import Place, SimBook, board_books
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen, invert, lean_of
from bookbot_bt.drivers.sim.hand import HandModel, HandPoses
from bookbot_bt.drivers.sim.physics import scene
from bookbot_bt.drivers.sim.physics.arm import JointWaver, PhysicsArm
from bookbot_bt.drivers.sim.physics.contacts import ContactSets, contact_sets
from bookbot_bt.drivers.sim.physics.faults import PhysicsFaults
from bookbot_bt.drivers.sim.physics.faults import add_welds as fault_welds
from bookbot_bt.drivers.sim.physics.gripper import PhysicsGripper
from bookbot_bt.drivers.sim.physics.materials import CLEAR_STEP_S, CLEARANCE_M, TIMESTEP_S
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.drivers.sim.truth import BookTruth, WorldTruth, book_truth
from bookbot_bt.library import LibraryMap, Shelf

#: How long the generated shelves may settle before time 0, s (simulated), in steps of
#: SETTLE_STEP_S (the world's own: at twice it, the contacts' time constant, clamped to
#: twice the step, softens and let rows fall that stand at the world's step).
SETTLE_S = 4.0
SETTLE_STEP_S = TIMESTEP_S
#: Far from every shelf (fingertips, m) the robot moves kinematically in steps of
#: QUIET_STEP_S; nearer, in steps of CLEAR_STEP_S while nothing is within its margins.
QUIET_M = 0.3
QUIET_STEP_S = 0.05
#: Physics steps before the robot's surroundings are looked at again after something was near.
RECHECK_STEPS = 10
#: The books' places are brought up to date (and their changes logged) every this many steps.
SYNC_EVERY = 25
#: How far outside its front edge a shelf still counts as the hand's workplace, m.
NEAR_SHELF_M = 0.15
#: A settling book that moved more than this, or tipped more than SETTLE_TIP_RAD, is logged.
SETTLE_MOVED_M = 0.001
SETTLE_TIP_RAD = math.radians(2.0)


class PhysicsWorld:
    """The library, its books and the robot's devices in one MuJoCo model."""

    kind = "physics"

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
                self.books.update((book.id, book) for book in books)
        self.generated = {book.id: frozen(book.T_shelf_book) for book in self.books.values()}
        self.arm_effort_n_m = tuple(_effort(robot, name) for name in scene.ARM_JOINTS)
        limits = {n: _effort(robot, n) for n in (*scene.ARM_JOINTS, *scene.FINGER_JOINTS)}
        self.spec = scene.build_spec(
            library,
            self.books.values(),
            robot.source,
            limits,
            scene.Frictions(settings.friction, settings.paper_friction, settings.board_friction),
        )
        fault_welds(self.spec, settings.fault, list(self.boards.values()))
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        self._index()
        pose = start if start is not None else self._start_pose()
        self.base = SimBase(cast(Any, self), pose, np.random.default_rng(seeds[0]))
        self.waver = Waver(
            np.random.default_rng(seeds[1]),
            settings.waver_m,
            settings.waver_period_s,
            settings.waver_rot,
        )
        arm0 = np.array(start_arm if start_arm is not None else _home_arm(), dtype=np.float64)
        self.arm = PhysicsArm(
            self, arm0, JointWaver(robot, self.waver), np.random.default_rng(seeds[3])
        )
        self.gripper = PhysicsGripper(self, robot.max_gripper_opening_m, settings.gripper_speed_mps)
        self.laser = SimLaser(cast(Any, self))
        self.camera = SimCamera(cast(Any, self), np.random.default_rng(seeds[2]))
        self.events: list[str] = []
        #: (clock time, kind, detail) of device events, as the geometric world keeps them.
        self.timeline: list[tuple[float, str, str]] = []
        self.fault = settings.fault  # an injected fault (kind, book id), for benchmarks
        self.fault_fired = ""
        self.faults = PhysicsFaults(self)
        self.version = 0
        self.approach_s = 0.0
        self._hand: HandPoses | None = None
        self._cameras: deque[tuple[float, FloatArray]] = deque()
        self._contacts: ContactSets | None = None
        self._synced = -1
        self.steps = 0
        self.place_robot(pose, arm0, 0.0)
        self.settle_s = self._settle()
        self.initial = {book.id: frozen(book.T_shelf_book) for book in self.books.values()}

    # --- the model's indices -------------------------------------------------------------
    def _index(self) -> None:
        m = self.model
        joint = [m.joint(name).id for name in scene.ARM_JOINTS]
        fingers = [m.joint(name).id for name in scene.FINGER_JOINTS]
        self._arm_q = np.array([m.jnt_qposadr[j] for j in joint])
        self._arm_v = np.array([m.jnt_dofadr[j] for j in joint])
        self._finger_q = np.array([m.jnt_qposadr[j] for j in fingers])
        self._finger_v = np.array([m.jnt_dofadr[j] for j in fingers])
        self._arm_act = np.array([m.actuator(name).id for name in scene.ARM_JOINTS])
        self._finger_act = np.array([m.actuator(name).id for name in scene.FINGER_JOINTS])
        base = [m.joint(name).id for name in scene.BASE_JOINTS]
        self._base_q = np.array([m.jnt_qposadr[j] for j in base])
        self._base_v = np.array([m.jnt_dofadr[j] for j in base])
        self._book_ids = [m.body(scene.book_body_name(b)).id for b in self.books]
        self._book_of = dict(zip(self._book_ids, self.books.values(), strict=True))
        self._book_set = frozenset(self._book_ids)
        self._order = {body: k for k, body in enumerate(self._book_ids)}
        self._poses: tuple[FloatArray, FloatArray] | None = None
        self._in_hand: frozenset[int] = frozenset()
        self._fallen: set[str] = set()
        self._recheck_at = 0
        self._left = m.body("finger_left_link").id
        self._right = m.body("finger_right_link").id
        self._floor = m.geom("floor").id
        first = m.body("link1").id  # the arm and the base's links are the robot's bodies
        robot = {b for b in range(m.nbody) if m.body_rootid[b] == m.body_rootid[first]}
        self._robot_geom = np.isin(m.geom_bodyid, sorted(robot))

    def _start_pose(self) -> Pose2D:
        start = self.settings.start
        if isinstance(start, tuple):
            return Pose2D(*start)
        return self.library.pose(start)

    # --- the robot's state in the model ---------------------------------------------------
    def arm_qpos(self) -> FloatArray:
        out: FloatArray = self.data.qpos[self._arm_q].copy()
        return out

    def arm_qvel(self) -> FloatArray:
        out: FloatArray = self.data.qvel[self._arm_v].copy()
        return out

    def opening_m(self) -> float:
        return float(np.sum(self.data.qpos[self._finger_q]))

    def opening_speed_mps(self) -> float:
        return float(np.sum(self.data.qvel[self._finger_v]))

    def squeeze_n(self) -> float:
        """How hard the fingers press inward (from the servos' forces), N."""
        return float(max(0.0, -float(np.mean(self.data.actuator_force[self._finger_act]))))

    def _set_base(self, pose: Pose2D, speed_mps: float = 0.0, turn_radps: float = 0.0) -> None:
        """The base's joints at its controller's pose, moving as it moves."""
        self.data.qpos[self._base_q] = (pose.x, pose.y, pose.yaw)
        self.data.qvel[self._base_v] = (
            speed_mps * math.cos(pose.yaw),
            speed_mps * math.sin(pose.yaw),
            turn_radps,
        )

    def place_robot(
        self, base: Pose2D, arm: FloatArray | None = None, opening_m: float | None = None
    ) -> None:
        """Put the robot somewhere at once (tests, `bookbot sim render`); goals are dropped."""
        self.base.stop()
        self.base.true_pose = base
        self.base.belief = base
        self.base.path.append((base.x, base.y))
        self._set_base(base)
        if arm is not None:
            q = np.array(arm, dtype=np.float64)
            self.arm.hold(q)
            self.data.qpos[self._arm_q] = q + self.arm.offsets
            self.data.qvel[self._arm_v] = 0.0
            self.data.ctrl[self._arm_act] = q + self.arm.offsets
        if opening_m is not None:
            self.gripper.stop()
            self.data.qpos[self._finger_q] = 0.5 * float(opening_m)
            self.data.qvel[self._finger_v] = 0.0
            self.gripper.goal_m = self.gripper.target_m = float(opening_m)
            self.data.ctrl[self._finger_act] = 0.5 * float(opening_m)
        mujoco.mj_forward(self.model, self.data)
        self._hand = None
        self._contacts = None

    # --- time ----------------------------------------------------------------------
    def step_to(self, now_s: float) -> None:
        """Advance the whole world to clock time ``now_s`` (earlier times are ignored)."""
        while self.now_s < now_s - 1e-9:
            quiet_s = self._quiet_s()
            if quiet_s > 0.0:
                self._kinematic_step(min(quiet_s, now_s - self.now_s))
            else:
                self._physics_step()

    def _quiet_s(self) -> float:
        """How long the robot may move kinematically now (0: MuJoCo must step).

        Only while no book is awake or held and no geom of the robot reports anything
        within its margin: then `QUIET_STEP_S` with the fingers far from every shelf and
        every book on a shelf, else `CLEAR_STEP_S` (no robot point moves past its margin).
        """
        awake = self.data.body_awake[self._book_ids]
        if np.any(awake == int(mujoco.mjtSleepState.mjS_AWAKE)) or self.held_ids():
            return 0.0
        if not self._robot_clear():
            return 0.0
        if self._fallen:
            return CLEAR_STEP_S
        tips = self._tips_now()
        for shelf in self.library.shelves.values():
            sx, sy = shelf.to_shelf(float(tips[0]), float(tips[1]))
            dx = max(-NEAR_SHELF_M - sx, 0.0, sx - shelf.depth_m)
            dy = max(abs(sy) - shelf.length_m / 2 - 0.05, 0.0)
            if math.hypot(dx, dy) < QUIET_M:
                return CLEAR_STEP_S
        return QUIET_STEP_S

    def _tips_now(self) -> FloatArray:
        """The middle between the fingertips from the model's own kinematics (cheap)."""
        d = self.data
        length = self.hand_model.geometry.length_m
        tips = [
            d.xpos[b] + length * d.xmat[b].reshape(3, 3)[:, 0] for b in (self._left, self._right)
        ]
        out: FloatArray = 0.5 * (tips[0] + tips[1])
        return out

    def _robot_clear(self) -> bool:
        """Whether no geom of the robot has anything within `CLEARANCE_M` now (MuJoCo's
        collision run with that margin on the robot's geoms; not again for
        `RECHECK_STEPS` steps after it found something)."""
        if self.steps < self._recheck_at:
            return False
        m, d = self.model, self.data
        m.geom_margin[self._robot_geom] = CLEARANCE_M
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        m.geom_margin[self._robot_geom] = 0.0
        self._contacts = None
        n = int(d.ncon)
        near = n > 0 and bool(np.any(self._robot_geom[np.asarray(d.contact.geom[:n])]))
        if near:
            self._recheck_at = self.steps + RECHECK_STEPS
        return not near

    def _physics_step(self) -> None:
        dt = TIMESTEP_S
        t = self.now_s + dt
        d = self.data
        self.base.step(dt)
        self._set_base(self.base.true_pose, *self.base.velocity())
        pose = self.base.true_pose
        d.ctrl[self._arm_act] = self.arm.command(t, dt, (pose.x, pose.y, pose.yaw))
        goal_m, force_n = self.gripper.command(dt)
        force_n = self.faults.finger_force_n(force_n)
        d.ctrl[self._finger_act] = 0.5 * goal_m
        self.model.actuator_forcerange[self._finger_act] = (-force_n, force_n)
        mujoco.mj_step(self.model, d)
        self.steps += 1
        self.now_s = t
        self._hand = None
        self._contacts = None
        reason = self.arm.observe(t, dt, d.actuator_force[self._arm_act])
        if reason:
            self.log(t, f"arm: {reason}")
        self.gripper.observe(dt)
        self._remember_camera()
        if self.steps % SYNC_EVERY == 0:
            self._sync()  # the books' places, and their changes logged, every few steps
            self.faults.after_step()

    def _kinematic_step(self, dt: float) -> None:
        """Nothing to touch: the base and the joints follow their goals exactly."""
        t = self.now_s + dt
        d = self.data
        self.base.step(dt)
        self._set_base(self.base.true_pose)
        pose = self.base.true_pose
        q = self.arm.command(t, dt, (pose.x, pose.y, pose.yaw))
        d.qvel[self._arm_v] = (q - d.qpos[self._arm_q]) / dt
        d.qpos[self._arm_q] = q
        d.ctrl[self._arm_act] = q
        goal_m, _ = self.gripper.command(dt)
        d.qvel[self._finger_v] = (0.5 * goal_m - d.qpos[self._finger_q]) / dt
        d.qpos[self._finger_q] = 0.5 * goal_m
        d.ctrl[self._finger_act] = 0.5 * goal_m
        d.time = t
        self.now_s = t
        self._hand = None
        self._contacts = None
        self.arm.observe(t, dt, np.zeros(len(self._arm_act)))
        self.gripper.observe(dt)
        self._remember_camera()

    def _settle(self) -> float:
        """Let the generated shelves come to rest before time 0; returns how long it took."""
        m, d = self.model, self.data
        awake = int(mujoco.mjtSleepState.mjS_AWAKE)
        m.opt.timestep = SETTLE_STEP_S  # coarser: only resting books move
        steps = round(SETTLE_S / SETTLE_STEP_S)
        k = 0
        for k in range(1, steps + 1):
            mujoco.mj_step(m, d)
            if k % 25 == 0 and not np.any(d.body_awake[self._book_ids] == awake):
                break
        m.opt.timestep = TIMESTEP_S
        d.time = 0.0
        self._contacts = None
        self._sync(force=True)
        for book in self.books.values():
            before = self.generated[book.id]
            moved = float(np.linalg.norm(book.T_shelf_book[:3, 3] - before[:3, 3]))
            tipped = abs(lean_of(book.T_shelf_book) - lean_of(before))
            if moved > SETTLE_MOVED_M or tipped > SETTLE_TIP_RAD:
                self.log(
                    0.0,
                    f"settling: {book.id} moved {moved * 1e3:.1f} mm, lean"
                    f" {math.degrees(lean_of(before)):.1f} -> "
                    f"{math.degrees(lean_of(book.T_shelf_book)):.1f} deg",
                )
        return k * SETTLE_STEP_S

    def log(self, t: float, text: str) -> None:
        self.events.append(f"{t:8.3f} s  {text}")

    def mark(self, kind: str, detail: str = "") -> None:
        """Note a device event on the timeline (benchmarks charge and judge by it)."""
        self.timeline.append((self.now_s, kind, detail))

    # --- the hand --------------------------------------------------------------------
    def hand(self) -> HandPoses:
        """The true poses of the hand's frames now (the joints as they are, waver included)."""
        if self._hand is None:
            self._hand = self.hand_model.poses(
                self.base.true_pose, self.arm_qpos(), self.opening_m(), np.zeros(3)
            )
        return self._hand

    def camera_pose_at(self, t_s: float) -> tuple[float, FloatArray]:
        """The camera's true pose at (about) ``t_s``, not later than now: (time, pose)."""
        if t_s >= self.now_s - 1e-9 or not self._cameras:
            return self.now_s, self.hand()["camera"]
        for when, pose in reversed(self._cameras):
            if when <= t_s + 1e-9:
                return when, pose
        return self._cameras[0]

    def _remember_camera(self) -> None:
        """Keep the camera's recent poses while frames show the past (``latency_ms``)."""
        latency = self.settings.latency_s
        if latency <= 0.0:
            return
        self._cameras.append((self.now_s, self.hand()["camera"]))
        while len(self._cameras) > 2 and self._cameras[1][0] < self.now_s - latency - 0.1:
            self._cameras.popleft()

    def tips(self, hand: HandPoses) -> FloatArray:
        """The middle between the two fingertips, world frame."""
        half = 0.5 * self.hand_model.geometry.length_m
        left = hand.plate_left[:3, 3] + half * hand.plate_left[:3, 0]
        right = hand.plate_right[:3, 3] + half * hand.plate_right[:3, 0]
        out: FloatArray = 0.5 * (left + right)
        return out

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

    # --- the books -------------------------------------------------------------------
    def contacts(self) -> ContactSets:
        """The present contacts' sets; while the fingers squeeze, a book that was held and
        still touches a pad stays held (one pad's contact may flicker for a step)."""
        if self._contacts is None:
            sets = contact_sets(
                self.model, self.data, self._book_set, self._left, self._right, self._floor
            )
            if not sets.held and self._in_hand and self.gripper.holding():
                kept = self._in_hand & (sets.left | sets.right)
                sets = dataclasses.replace(sets, held=kept)
            self._contacts = sets
        return self._contacts

    def held_ids(self) -> frozenset[int]:
        return self.contacts().held

    @property
    def held(self) -> list[SimBook]:
        """The books between the fingers."""
        self._sync()
        return [self._book_of[b] for b in sorted(self.held_ids())]

    def _sync(self, *, force: bool = False) -> None:
        """Copy the moved books' poses and the places from the model (once per step)."""
        if self._synced == self.steps and not force:
            return
        self._synced = self.steps
        d = self.data
        contacts = self.contacts()
        positions = d.xpos[self._book_ids]
        rotations = d.xmat[self._book_ids]
        if force or self._poses is None:
            moved = np.ones(len(self._book_ids), dtype=bool)
        else:
            moved = np.any(np.abs(positions - self._poses[0]) > 1e-9, axis=1) | np.any(
                np.abs(rotations - self._poses[1]) > 1e-9, axis=1
            )
        self._poses = (positions.copy(), rotations.copy())
        check = {int(k) for k in np.flatnonzero(moved)}
        check |= {self._order[b] for b in contacts.held | contacts.floor | self._in_hand}
        self._in_hand = contacts.held
        for k in sorted(check):
            body = self._book_ids[k]
            book = self._book_of[body]
            if moved[k]:
                T = np.eye(4)
                T[:3, :3] = rotations[k].reshape(3, 3)
                T[:3, 3] = positions[k]
                shelf = self.library.shelf(book.shelf)
                book.T_world_book = frozen(T)
                book.T_shelf_book = frozen(invert(shelf.T_world_shelf(book.board)) @ T)
            place = self._place_of(book, body, contacts)
            if place is not book.place:
                self.log(self.now_s, f"{book.id}: {book.place.value} -> {place.value}")
                book.place = place
        if np.any(moved):
            self.version += 1

    def set_pose(self, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None:
        """Put a book of a board at ``T`` (shelf frame) at once, at rest (injected faults)."""
        T_world = shelf.T_world_shelf(board) @ T
        joint = self.model.body(scene.book_body_name(book.id)).jntadr[0]
        q, v = self.model.jnt_qposadr[joint], self.model.jnt_dofadr[joint]
        self.data.qpos[q : q + 3] = T_world[:3, 3]
        self.data.qpos[q + 3 : q + 7] = scene.quat_of(T_world[:3, :3])
        self.data.qvel[v : v + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)
        book.T_shelf_book = frozen(T)
        book.T_world_book = frozen(T_world)
        self._hand = None
        self._contacts = None
        self.version += 1

    def _place_of(self, book: SimBook, body: int, contacts: ContactSets) -> Place:
        """On the floor (once it touched it, for good), held, on a shelf, or else loose in
        the aisle (falling, or lying on the robot), which counts as the floor."""
        if book.id in self._fallen or body in contacts.floor:
            self._fallen.add(book.id)
            return Place.FLOOR
        if body in contacts.held:
            return Place.GRIPPER
        x, y = float(self.data.xipos[body][0]), float(self.data.xipos[body][1])
        return Place.SHELF if self.shelf_at(x, y, 0.0) else Place.FLOOR

    def board_books(self, shelf_id: str, board: int) -> list[SimBook]:
        """The books that belong to a board (on it or held from it), left to right now."""
        self._sync()
        books = [b for b in self.boards[(shelf_id, board)] if b.place is not Place.FLOOR]
        return sorted(books, key=lambda b: -float(b.T_shelf_book[1, 3]))

    # --- ground truth ----------------------------------------------------------------
    def truth(self) -> WorldTruth:
        """What is really where, for tests and benchmarks (the geometric world's shape)."""
        self._sync()
        books: dict[str, BookTruth] = {
            book_id: book_truth(book, self.initial[book_id]) for book_id, book in self.books.items()
        }
        contacts = self.contacts()
        held = [self._book_of[b] for b in sorted(contacts.held)]
        clean = bool(held) and contacts.held <= contacts.pinched | contacts.left | contacts.right
        return WorldTruth(
            time_s=self.now_s,
            base_pose=self.base.true_pose,
            base_belief=self.base.belief,
            books=books,
            in_gripper=tuple(books[b.id] for b in held),
            holding=self.gripper.holding(),
            grasp_clean=(clean and not contacts.touching) if held else None,
            on_floor=tuple(b for b in books.values() if b.place == "floor"),
            gripper_width_m=self.opening_m(),
            arm_q=frozen(self.arm_qpos()),
            T_world_camera=self.hand()["camera"],
            events=tuple(self.events),
        )

    def mjcf(self) -> str:
        """The model as MJCF text."""
        return str(self.spec.to_xml())


def _effort(robot: Any, joint: str) -> float:
    model = robot.model
    return float(model.effortLimit[model.joints[model.getJointId(joint)].idx_v])


def _home_arm() -> FloatArray:
    from bookbot_bt.kinematics.robot import HOME_ARM

    return np.array(HOME_ARM, dtype=np.float64)
