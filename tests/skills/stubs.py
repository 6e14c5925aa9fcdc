"""Scripted stand-ins for the driver interfaces, for skill tests without a simulator.

Each device keeps a script of the statuses its next goal reports, one per ``status()``
call (the last one repeats), and a log of every command it received. ``stop()`` is
recorded and makes the device idle, so a test can assert that preemption stopped it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import (
    DONE,
    IDLE,
    RUNNING,
    Arm,
    Camera,
    DriverSet,
    FloatArray,
    Frame,
    GoalStatus,
    Gripper,
    JointTrajectory,
    LaserProjector,
    MobileBase,
    Pose2D,
)
from bookbot_bt.errors import BookbotError
from bookbot_bt.skills.support.planner import ArmPlan


class PlanningError(BookbotError):
    """What the stub planner raises when told to fail."""


ARM_JOINTS = ("j1", "j2", "j3", "j4", "j5", "j6")


class Script:
    """The statuses a device's goals report: ``then(RUNNING, DONE)`` or a callable."""

    def __init__(self) -> None:
        self.next: list[GoalStatus] = [RUNNING, DONE]
        self.queue: list[GoalStatus] = []
        self.current: GoalStatus = IDLE
        self.stopped = 0
        self.commands: list[tuple[str, object]] = []

    def start(self, command: str, argument: object) -> None:
        self.commands.append((command, argument))
        self.queue = list(self.next)
        self.current = RUNNING

    def poll(self) -> GoalStatus:
        if self.current.running and self.queue:
            self.current = self.queue.pop(0) if len(self.queue) > 1 else self.queue[0]
        return self.current

    def stop(self) -> None:
        self.stopped += 1
        self.current = IDLE
        self.queue = []


class StubBase(MobileBase):
    """A base that jumps to the last waypoint when its script says DONE."""

    def __init__(self) -> None:
        self.script = Script()
        self.pose = Pose2D(0.0, 0.0, 0.0)
        self._goal: Pose2D | None = None

    def follow_path(
        self, waypoints: Sequence[Pose2D], *, speed_mps: float = 0.3, tolerance_m: float = 0.01
    ) -> None:
        self.script.start("follow_path", list(waypoints))
        self._goal = waypoints[-1]

    def status(self) -> GoalStatus:
        status = self.script.poll()
        if status.done and self._goal is not None:
            self.pose = self._goal
        return status

    def stop(self) -> None:
        self.script.stop()

    def odometry(self) -> Pose2D:
        return self.pose

    def velocity(self) -> tuple[float, float]:
        return (0.3, 0.0) if self.script.current.running else (0.0, 0.0)


class StubArm(Arm):
    """An arm that jumps to its goal (or a trajectory's end) when its script says DONE."""

    def __init__(self) -> None:
        self.script = Script()
        self.q = np.zeros(len(ARM_JOINTS))
        self._goal: FloatArray | None = None

    @property
    def joint_names(self) -> tuple[str, ...]:
        return ARM_JOINTS

    def move_to(self, positions: Sequence[float], *, duration_s: float | None = None) -> None:
        self.script.start("move_to", np.array(positions, dtype=float))
        self._goal = np.array(positions, dtype=float)

    def follow(self, trajectory: JointTrajectory) -> None:
        self.script.start("follow", trajectory)
        self._goal = np.array(trajectory.positions[-1], dtype=float)

    def status(self) -> GoalStatus:
        status = self.script.poll()
        if status.done and self._goal is not None:
            self.q = self._goal
        return status

    def stop(self) -> None:
        self.script.stop()

    def joint_positions(self) -> FloatArray:
        out = np.array(self.q, dtype=float)
        out.setflags(write=False)
        return out

    def joint_velocities(self) -> FloatArray:
        return np.zeros(len(ARM_JOINTS))

    def joint_loads(self) -> FloatArray:
        out = np.array(getattr(self, "loads", np.zeros(len(ARM_JOINTS))), dtype=float)
        out.setflags(write=False)
        return out


class StubGripper(Gripper):
    """Fingers that reach their width when DONE; ``contact_m`` is where a close stops."""

    def __init__(self) -> None:
        self.script = Script()
        self.opening_m = 0.06
        self.contact_m: float | None = None
        #: Where successive closes stop (None: on nothing); once used up, ``contact_m``.
        self.contacts: list[float | None] = []
        self.hold = False
        self._goal_m: float | None = None

    def open_to(self, width_m: float) -> None:
        self.script.start("open_to", width_m)
        self._goal_m = width_m
        self.hold = False

    def grasp(self, *, force_n: float = 10.0) -> None:
        self.script.start("grasp", force_n)
        self._goal_m = -1.0

    def status(self) -> GoalStatus:
        status = self.script.poll()
        if status.done and self._goal_m is not None:
            if self._goal_m >= 0.0:
                self.opening_m = self._goal_m
            else:
                contact = self.contacts.pop(0) if self.contacts else self.contact_m
                self.hold = contact is not None
                self.opening_m = contact if contact is not None else 0.0
            self._goal_m = None
        return status

    def stop(self) -> None:
        self.script.stop()

    def width(self) -> float:
        return self.opening_m

    def holding(self) -> bool:
        return self.hold


class StubCamera(Camera):
    """Frames from ``render(laser_on)``; ``fail`` makes capture raise a DriverError."""

    def __init__(self, clock: SimClock, laser: StubLaser) -> None:
        self.clock = clock
        self.laser = laser
        self.fail = False
        self.captures = 0
        self.render: Callable[[bool], np.ndarray] = lambda on: np.full(
            (440, 512), 220 if on else 100, dtype=np.uint8
        )

    def capture(self) -> Frame:
        if self.fail:
            raise DriverError("no frame", device="camera")
        self.captures += 1
        on = self.laser.is_on()
        return Frame(self.render(on), self.clock.now(), laser_on=on)


class StubLaser(LaserProjector):
    """A laser that remembers every switch."""

    def __init__(self) -> None:
        self.on = False
        self.history: list[bool] = []

    def set(self, on: bool) -> None:
        self.on = on
        self.history.append(on)

    def is_on(self) -> bool:
        return self.on


def stub_drivers(clock: SimClock) -> DriverSet:
    """One of each stub device."""
    laser = StubLaser()
    return DriverSet(
        base=StubBase(),
        arm=StubArm(),
        gripper=StubGripper(),
        camera=StubCamera(clock, laser),
        laser=laser,
    )


def translation(x: float, y: float, z: float) -> FloatArray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


class StubPlanner:
    """A scripted `bookbot_bt.skills.support.planner.Planner`.

    A scan pose encodes where the camera goes: ``q = (y_m, distance_m, 0, 0, 0, 0)`` in
    the shelf frame of the last ``scan_pose`` call, and ``camera_pose`` decodes it, with
    the camera parallel to the shelf 0.1 m above the board. Plans are short straight
    moves of the arm, one per phase, each 0.1 rad on every joint. ``fail`` makes planning raise.
    """

    def __init__(self) -> None:
        self.T_world_shelf = np.eye(4)
        self.fail = ""
        self.extractions: list[object] = []
        self.margins: list[float] = []
        self.cameras: list[FloatArray] = []
        self.insertions: list[object] = []

    @property
    def arm_joint_names(self) -> tuple[str, ...]:
        return ARM_JOINTS

    def camera_pose(self, base: Pose2D, q_arm: FloatArray) -> FloatArray:
        T: FloatArray = self.T_world_shelf @ translation(-float(q_arm[1]), float(q_arm[0]), 0.1)
        return T

    def scan_pose(
        self,
        T_world_shelf: FloatArray,
        y_m: float,
        distance_m: float,
        base: Pose2D,
        q_arm: FloatArray,
    ) -> FloatArray:
        self._check()
        self.T_world_shelf = np.asarray(T_world_shelf)
        return np.array([y_m, distance_m, 0.0, 0.0, 0.0, 0.0])

    def _plan(self, names: Sequence[str], q_arm: FloatArray, kind: str) -> ArmPlan:
        self._check()
        phases = {}
        q = np.array(q_arm, dtype=float)
        for name in names:
            target = q + 0.1
            phases[name] = JointTrajectory(ARM_JOINTS, np.array([0.0, 1.0]), np.stack([q, target]))
            q = target
        return ArmPlan(phases, 0.03, np.eye(4), kind)

    def extraction(
        self,
        book: object,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: object,
    ) -> ArmPlan:
        self.extractions.append(book)
        self.margins.append(margin_m)
        self.cameras.append(np.asarray(T_world_camera))
        phases = ("approach", "swing_down", "pull", "lift", "carry")
        return self._plan(phases, q_arm, "extraction")

    def insertion(
        self,
        book: object,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: object,
    ) -> ArmPlan:
        self.insertions.append(book)
        phases = ("approach", "lower", "insert", "swing_up", "retreat")
        return self._plan(phases, q_arm, "return")

    def named_pose(self, name: str) -> FloatArray:
        self._check()
        return np.full(len(ARM_JOINTS), 0.5 if name == "home" else -0.5)

    def _check(self) -> None:
        if self.fail:
            raise PlanningError(self.fail)
