"""The device interfaces that skills use (ARCHITECTURE.md, Drivers).

Goals are non-blocking: ``move_to(...)``, ``follow_path(...)``, ``open_to(...)`` return at
once and ``status()`` says whether the goal is running, done or failed (with a reason).
``stop()`` cancels the current goal and holds the device still. Real, emulated and
simulated implementations all subclass these; skills import nothing else from `drivers`.
"""

from __future__ import annotations

import enum
import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from concurrent.futures import CancelledError, Future
from concurrent.futures import TimeoutError as FutureTimeout
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


class GoalState(enum.Enum):
    """Where a device's current goal stands."""

    IDLE = "idle"
    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(frozen=True)
class GoalStatus:
    """The state of a device's current goal and, when it failed, why."""

    state: GoalState
    reason: str = ""

    @property
    def running(self) -> bool:
        return self.state is GoalState.RUNNING

    @property
    def done(self) -> bool:
        return self.state is GoalState.DONE

    @property
    def failed(self) -> bool:
        return self.state is GoalState.FAILED


IDLE = GoalStatus(GoalState.IDLE)
RUNNING = GoalStatus(GoalState.RUNNING)
DONE = GoalStatus(GoalState.DONE)


def failed(reason: str) -> GoalStatus:
    """A failed status carrying its reason."""
    return GoalStatus(GoalState.FAILED, reason)


@dataclass(frozen=True)
class Pose2D:
    """A pose on the floor plan: x, y in metres, yaw in radians (world frame)."""

    x: float
    y: float
    yaw: float

    def distance_to(self, other: Pose2D) -> float:
        return math.hypot(other.x - self.x, other.y - self.y)


@dataclass(frozen=True)
class JointTrajectory:
    """Time-stamped joint positions: ``times_s`` (N,), ``positions`` (N, len(joint_names)).

    Times are relative to the start of execution and strictly increasing; the first row is
    where the motion starts.
    """

    joint_names: tuple[str, ...]
    times_s: FloatArray
    positions: FloatArray

    def __post_init__(self) -> None:
        times = np.array(self.times_s, dtype=np.float64)
        positions = np.array(self.positions, dtype=np.float64)
        if positions.ndim != 2 or positions.shape != (times.size, len(self.joint_names)):
            raise ValueError(
                f"positions must be ({times.size}, {len(self.joint_names)}), got {positions.shape}"
            )
        if times.size and np.any(np.diff(times) <= 0):
            raise ValueError("trajectory times must be strictly increasing")
        times.setflags(write=False)
        positions.setflags(write=False)
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "positions", positions)

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1]) if self.times_s.size else 0.0

    def sample(self, t_s: float) -> FloatArray:
        """Positions at time ``t_s`` by linear interpolation (clamped to the ends)."""
        columns = range(len(self.joint_names))
        return np.array([np.interp(t_s, self.times_s, self.positions[:, j]) for j in columns])


@dataclass(frozen=True)
class Frame:
    """One camera image: 8-bit grey (rows, cols) and the clock time it was exposed."""

    image: npt.NDArray[np.uint8]
    stamp_s: float
    laser_on: bool = False


class Device(ABC):
    """What every device has: a goal status, a stop and a close."""

    name: str = "device"

    @abstractmethod
    def status(self) -> GoalStatus:
        """The state of the current goal (IDLE when none was given)."""

    @abstractmethod
    def stop(self) -> None:
        """Cancel the current goal and hold still. Safe to call at any time, twice."""

    def close(self) -> None:  # noqa: B027  (optional hook; most devices hold nothing)
        """Release the port or handle; the device is unusable afterwards."""


class MobileBase(Device):
    """The wheeled base: follows straight lines between waypoints on the floor plan."""

    name = "base"

    @abstractmethod
    def follow_path(
        self, waypoints: Sequence[Pose2D], *, speed_mps: float = 0.3, tolerance_m: float = 0.01
    ) -> None:
        """Start driving along the lines through ``waypoints``; stop at the last one."""

    def move_to(self, goal: Pose2D, *, speed_mps: float = 0.3, tolerance_m: float = 0.01) -> None:
        """Start driving straight to ``goal``."""
        self.follow_path([goal], speed_mps=speed_mps, tolerance_m=tolerance_m)

    @abstractmethod
    def odometry(self) -> Pose2D:
        """Where the base believes it is (world frame), from its wheel odometry."""

    @abstractmethod
    def velocity(self) -> tuple[float, float]:
        """Forward speed in m/s and turn rate in rad/s."""


class Arm(Device):
    """The 6-DOF arm; joints named as in the robot description (``joint_names``)."""

    name = "arm"

    @property
    @abstractmethod
    def joint_names(self) -> tuple[str, ...]:
        """The arm's joints, in the order of every vector this interface takes or gives."""

    @abstractmethod
    def move_to(self, positions: Sequence[float], *, duration_s: float | None = None) -> None:
        """Start moving to joint ``positions`` (rad); within velocity limits, synchronised."""

    @abstractmethod
    def follow(self, trajectory: JointTrajectory) -> None:
        """Start executing a time-stamped joint trajectory."""

    @abstractmethod
    def joint_positions(self) -> FloatArray:
        """Measured joint positions in rad (read-only array)."""

    @abstractmethod
    def joint_velocities(self) -> FloatArray:
        """Measured joint velocities in rad/s (read-only array)."""

    def joint_loads(self) -> FloatArray:
        """Measured joint loads, signed fractions of each servo's rated torque (read-only).

        Readings are noisy and lag the truth (a servo's present load or current); NaN for
        a joint whose driver cannot tell. A joint pressing against something shows a
        load near 1 well before the servo's own overload error fails the goal.
        """
        out = np.full(len(self.joint_names), np.nan)
        out.setflags(write=False)
        return out


class Gripper(Device):
    """Two flat fingers sliding symmetrically."""

    name = "gripper"

    @abstractmethod
    def open_to(self, width_m: float) -> None:
        """Start moving the fingers to an opening of ``width_m``."""

    @abstractmethod
    def grasp(self, *, force_n: float = 10.0) -> None:
        """Start a gentle close that stops on contact (status DONE on contact or closed)."""

    @abstractmethod
    def width(self) -> float:
        """The present opening between the fingers, in metres."""

    @abstractmethod
    def holding(self) -> bool:
        """Whether the fingers are stopped on an object (from the motor current)."""


class FrameRequest:
    """A frame asked of a camera, delivered later: poll `done()`, then take `result()`.

    A camera exposes and delivers frames in its own time (a real one at its frame rate,
    the simulated one rendering in its own thread), so a skill asks for a frame with
    `Camera.request` and polls on the following ticks instead of waiting inside one.
    ``due_s`` is the clock time by which a simulated camera's frame counts as delivered
    (the exposure instant): under the simulated clock the world does not move past it
    until the frame is ready (`bookbot_bt.lockstep`). None for a real device.
    """

    def __init__(self, future: Future[Frame], *, due_s: float | None = None) -> None:
        self.future = future
        self.due_s = due_s
        self._hooks: list[Callable[[Frame], None]] = []
        self._delivered = False

    @classmethod
    def ready(cls, frame: Frame) -> FrameRequest:
        """A request already answered (a driver that can only grab on the spot)."""
        future: Future[Frame] = Future()
        future.set_result(frame)
        return cls(future)

    def done(self) -> bool:
        """Whether the frame (or the camera's error) is there, or the request was cancelled."""
        return self.future.done()

    def cancelled(self) -> bool:
        return self.future.cancelled()

    def cancel(self) -> None:
        """Nobody waits for the frame any more: it is dropped when it comes."""
        self.future.cancel()

    def on_result(self, hook: Callable[[Frame], None]) -> None:
        """Call ``hook(frame)`` once, in the thread that takes the result (a recording tap)."""
        self._hooks.append(hook)

    def result(self, timeout_s: float | None = None) -> Frame:
        """The frame; waits up to ``timeout_s`` (None: for ever) when it is not there yet.

        Raises:
            DriverError: the camera failed, the request was cancelled, or it timed out.
        """
        from bookbot_bt.drivers.errors import DriverError

        try:
            frame = self.future.result(timeout=timeout_s)
        except CancelledError:
            raise DriverError("the frame request was cancelled", device="camera") from None
        except FutureTimeout:
            raise DriverError(
                f"no frame within {timeout_s:g} s of the request", device="camera"
            ) from None
        if not self._delivered:
            self._delivered = True
            for hook in self._hooks:
                hook(frame)
        return frame


class Camera(Device):
    """The hand camera; grey frames with their clock time.

    Skills use `request` (returns at once) and poll the request; `capture` waits for the
    frame and is for tools and tests outside the tick.
    """

    name = "camera"

    #: How long `capture` waits for a requested frame (s).
    capture_timeout_s: float = 10.0

    @abstractmethod
    def capture(self) -> Frame:
        """The newest frame (8-bit grey). Raises DriverError when none can be had."""

    def request(self) -> FrameRequest:
        """Ask for the next frame exposed from now on; returns at once (see `FrameRequest`).

        The default grabs on the spot with `capture` (a driver with nothing faster);
        drivers that expose in their own thread override it.
        """
        return FrameRequest.ready(self.capture())

    def status(self) -> GoalStatus:
        return IDLE

    def stop(self) -> None:
        return None


class LaserProjector(Device):
    """The laser slit projector, switched on and off."""

    name = "laser"

    @abstractmethod
    def set(self, on: bool) -> None:
        """Switch the laser on or off (takes effect at once)."""

    @abstractmethod
    def is_on(self) -> bool:
        """Whether the laser is on."""

    def status(self) -> GoalStatus:
        return IDLE

    def stop(self) -> None:
        self.set(False)


@dataclass
class DriverSet:
    """The robot's devices, handed to the tree at setup (``setup(drivers=...)``).

    ``step`` is the simulation's hook: the runner calls it once per tick with the clock's
    time so that simulated devices advance; on hardware it does nothing.
    """

    base: MobileBase
    arm: Arm
    gripper: Gripper
    camera: Camera
    laser: LaserProjector
    simulated: bool = False
    world: object | None = field(default=None, repr=False)

    def devices(self) -> tuple[Device, ...]:
        return (self.base, self.arm, self.gripper, self.camera, self.laser)

    def step(self, now_s: float) -> None:
        """Advance simulated devices to clock time ``now_s`` (no-op on hardware)."""
        stepper = getattr(self.world, "step_to", None)
        if stepper is not None:
            stepper(now_s)

    def stop_all(self) -> list[str]:
        """Stop every device; returns the errors met on the way (never raises)."""
        errors = []
        for device in self.devices():
            try:
                device.stop()
            except Exception as error:  # a safe stop tries every device
                errors.append(f"{device.name}: {error}")
        return errors

    def close_all(self) -> list[str]:
        """Stop, then close every device; returns the errors met (never raises)."""
        errors = self.stop_all()
        for device in self.devices():
            try:
                device.close()
            except Exception as error:
                errors.append(f"{device.name}: {error}")
        return errors
