"""The physics world: the same library, books and robot as the geometric one, MuJoCo deciding.

`PhysicsWorld` has the geometric world's (`drivers.sim.world.SimWorld`) face: the five
devices (`base`, `arm`, `gripper`, `camera`, `laser`), `step_to(now_s)`, `hand()`,
`board_books()`, `place_robot()` and `truth()`, so the sim drivers, every skill and every
tree run on it unchanged. Inside, one MuJoCo model (`drivers.sim.physics.scene`) holds the
shelves, the generated books as free bodies and the robot. This module builds it and
holds the robot's state in it; `stepping` advances it (`step_to`), `places` reads the
books out of it (`contacts`, `board_books`, `truth`), `faults` injects the bench's faults,
and `drivers.sim.common` has what both worlds share (the workplace, the log, the camera's
past).

Made from the seed exactly as the geometric world (the same books, the same base noise,
wavering and camera noise), then left to settle with the robot at its start before time 0:
a book the generated rows left where it cannot stand moves then, and the settling is
logged as the first events.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, cast

import mujoco
import numpy as np

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.arm import Waver
from bookbot_bt.drivers.sim.base import SimBase
from bookbot_bt.drivers.sim.books import SimBook, board_books
from bookbot_bt.drivers.sim.calibration import camera_error, offset_library
from bookbot_bt.drivers.sim.common import WorldCommon
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen
from bookbot_bt.drivers.sim.hand import HandModel, HandPoses
from bookbot_bt.drivers.sim.physics import places, scene, stepping
from bookbot_bt.drivers.sim.physics.arm import JointWaver, PhysicsArm
from bookbot_bt.drivers.sim.physics.contacts import ContactSets
from bookbot_bt.drivers.sim.physics.faults import PhysicsFaults
from bookbot_bt.drivers.sim.physics.faults import add_welds as fault_welds
from bookbot_bt.drivers.sim.physics.gripper import PhysicsGripper
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.drivers.sim.truth import WorldTruth
from bookbot_bt.library import LibraryMap, Shelf


class PhysicsWorld(WorldCommon):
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

        # The calibration errors, drawn as the geometric world draws them (the same stream,
        # the same order): the robot is told `map`; the shelves stand where `library` says.
        calibration = np.random.default_rng([settings.seed, 99])
        self.map = library
        self.library = library = offset_library(library, settings.shelf_offset_m, calibration)
        self.settings = settings
        self.robot = robot
        self.sensor = sensor
        self.now_s = 0.0
        seeds = np.random.SeedSequence(settings.seed).spawn(4)
        self.hand_model = HandModel(robot)
        self.hand_model.camera_error = camera_error(
            settings.camera_offset_m, settings.camera_rot, calibration
        )
        #: true joint angle minus what the encoders read (a calibration error), rad
        self.joint_offsets = settings.joint_offset * calibration.uniform(
            -1.0, 1.0, len(robot.arm_joint_names)
        )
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
        pose = start if start is not None else self.start_pose()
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
        self.settle_s = stepping.settle_shelves(self)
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

    # --- the hand --------------------------------------------------------------------
    def hand(self) -> HandPoses:
        """The true poses of the hand's frames now (the joints as they are, waver included)."""
        if self._hand is None:
            self._hand = self.hand_model.poses(
                self.base.true_pose, self.arm_qpos(), self.opening_m(), np.zeros(3)
            )
        return self._hand

    # --- time and the books (drivers.sim.physics.stepping and .places) -------------------
    def step_to(self, now_s: float) -> None:
        """Advance the whole world to clock time ``now_s`` (earlier times are ignored)."""
        stepping.step_to(self, now_s)

    def contacts(self) -> ContactSets:
        """The present contacts' sets (`places.contacts`)."""
        return places.contacts(self)

    def held_ids(self) -> frozenset[int]:
        return places.held_ids(self)

    @property
    def held(self) -> list[SimBook]:
        """The books between the fingers."""
        return places.held(self)

    def _sync(self, *, force: bool = False) -> None:
        places.sync(self, force=force)

    def set_pose(self, book: SimBook, T: FloatArray, shelf: Shelf, board: int) -> None:
        """Put a book of a board at ``T`` (shelf frame) at once, at rest (injected faults)."""
        places.set_pose(self, book, T, shelf, board)

    def board_books(self, shelf_id: str, board: int) -> list[SimBook]:
        """The books that belong to a board (on it or held from it), left to right now."""
        return places.board_books(self, shelf_id, board)

    def truth(self) -> WorldTruth:
        """What is really where, for tests and benchmarks (the geometric world's shape)."""
        return places.truth(self)

    def mjcf(self) -> str:
        """The model as MJCF text."""
        return str(self.spec.to_xml())


def _effort(robot: Any, joint: str) -> float:
    model = robot.model
    return float(model.effortLimit[model.joints[model.getJointId(joint)].idx_v])


def _home_arm() -> FloatArray:
    from bookbot_bt.kinematics.robot import HOME_ARM

    return np.array(HOME_ARM, dtype=np.float64)
