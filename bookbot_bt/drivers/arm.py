"""The 6-DOF arm: X-series servos on a Dynamixel bus, one per joint.

Goals are non-blocking. The bounded I/O happens when the goal is polled: each `status()`,
`joint_positions()` or `joint_velocities()` runs one control cycle (`update`) unless one
ran less than ``poll_period_s`` ago on the clock: one sync read of present velocity and
position for every joint (addresses 128..135) and, while following a trajectory, one sync
write of the set-point sampled at the clock's time. With ``stream_hz`` > 0 a small thread
runs the cycle at that rate instead, so a trajectory streams smoothly however slowly the
tree ticks. A goal is DONE when every joint is within ``goal_tolerance_rad`` of it, FAILED
when that has not happened ``settle_timeout_s`` after its planned duration. Bus errors and
hardware faults raise (`DriverTimeout`, `ChecksumError`, `HardwareFault`) after the arm
tried to stop. A stop holds a present position read at that moment, or switches torque off
on a servo that cannot be read (`drivers.dynamixel.stop`); it never writes a stale goal.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.arm_motion import ArmMotion
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.dynamixel.health import raise_on_alert
from bookbot_bt.drivers.dynamixel.packet import le
from bookbot_bt.drivers.dynamixel.stop import stop_servos
from bookbot_bt.drivers.errors import DriverError, LimitError
from bookbot_bt.drivers.interfaces import IDLE, Arm, FloatArray, GoalStatus, JointTrajectory
from bookbot_bt.drivers.joints import JointSpec
from bookbot_bt.drivers.settings import ARM_KEYS as ARM_KEYS  # re-exported (docs test)
from bookbot_bt.drivers.settings import read_arm_settings
from bookbot_bt.drivers.streaming import Streamer

#: Present velocity (128, 4 bytes) and present position (132, 4 bytes) in one read.
FEEDBACK = (ct.PRESENT_VELOCITY.address, 8)


class DynamixelArm(Arm):
    """`Arm` over X-series servos; see the module docstring for when I/O happens."""

    def __init__(
        self,
        bus: DynamixelBus,
        joints: Sequence[JointSpec],
        *,
        clock: Clock | None = None,
        goal_tolerance_rad: float = 0.01,
        settle_timeout_s: float = 1.0,
        poll_period_s: float = 0.0,
        stream_hz: float = 0.0,
    ) -> None:
        self.bus = bus
        self.joints = tuple(joints)
        self.clock: Clock = clock if clock is not None else WallClock()
        self.poll_period_s = poll_period_s
        self.ids = [joint.servo_id for joint in self.joints]
        self._names = {joint.servo_id: joint.name for joint in self.joints}
        self._motion = ArmMotion(
            self.joints, goal_tolerance_rad=goal_tolerance_rad, settle_timeout_s=settle_timeout_s
        )
        self._positions = np.zeros(len(self.joints))
        self._velocities = np.zeros(len(self.joints))
        self._last_update_s = -np.inf
        self.cycles = 0
        self._limp: set[int] = set()  # servos a failed stop left without torque
        self._lock = threading.RLock()
        bus.attach()
        self._start()
        self._streamer = Streamer(self.update, stream_hz) if stream_hz > 0 else None

    @classmethod
    def from_params(
        cls,
        bus: DynamixelBus,
        params: Mapping[str, Any],
        *,
        source: str = "",
        clock: Clock | None = None,
    ) -> DynamixelArm:
        """An arm from its ``devices.arm`` section (docs/drivers.md)."""
        settings = read_arm_settings(params, source=source)
        return cls(
            bus,
            settings.joints,
            clock=clock,
            goal_tolerance_rad=settings.goal_tolerance_rad,
            settle_timeout_s=settings.settle_timeout_s,
            poll_period_s=settings.poll_period_s,
            stream_hz=settings.stream_hz,
        )

    def _start(self) -> None:
        """Hold where the servos are, then switch torque on."""
        for joint in self.joints:
            self.bus.ping(joint.servo_id)
        self._read_feedback()
        hold = {
            j.servo_id: le(j.to_ticks(q), 4)
            for j, q in zip(self.joints, self._positions, strict=True)
        }
        self.bus.sync_write(ct.PROFILE_VELOCITY.address, {i: le(0, 4) for i in self.ids})
        self.bus.sync_write(ct.GOAL_POSITION.address, hold)
        self.bus.sync_write(ct.TORQUE_ENABLE.address, {i: b"\x01" for i in self.ids})

    # -- the Arm interface ----------------------------------------------------------------

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(joint.name for joint in self.joints)

    def move_to(self, positions: Sequence[float], *, duration_s: float | None = None) -> None:
        goal = np.asarray(positions, dtype=np.float64)
        self._check_goal(goal)
        with self._guard():
            self._poll(force=True)
            self._rearm()
            speeds = self._motion.start_move(self._positions, goal, self.clock.now(), duration_s)
            profile = {
                j.servo_id: le(j.profile_velocity(s), 4)
                for j, s in zip(self.joints, speeds, strict=True)
            }
            self.bus.sync_write(ct.PROFILE_VELOCITY.address, profile)
            self._write_goal(goal)

    def follow(self, trajectory: JointTrajectory) -> None:
        reordered = self._motion.reorder(trajectory)
        for row in reordered.positions:
            self._check_goal(row)
        self._motion.check_speeds(reordered)
        with self._guard():
            self._poll(force=True)
            self._rearm()
            self.bus.sync_write(ct.PROFILE_VELOCITY.address, {i: le(0, 4) for i in self.ids})
            self._motion.start_follow(reordered, self.clock.now())
            self._write_goal(reordered.positions[0])

    def status(self) -> GoalStatus:
        if self._motion.idle:
            return IDLE
        with self._guard():
            self._poll()
            return self._motion.status(self._positions, self.clock.now())

    def joint_positions(self) -> FloatArray:
        with self._guard():
            self._poll()
        out: FloatArray = self._positions.copy()
        out.setflags(write=False)
        return out

    def joint_velocities(self) -> FloatArray:
        with self._guard():
            self._poll()
        out: FloatArray = self._velocities.copy()
        out.setflags(write=False)
        return out

    def stop(self) -> None:
        """Cancel the goal and hold each joint where it is now (docs/drivers.md, Stop policy).

        The hold is the present position read now (with retries), never one read before;
        a joint whose servo cannot be read has its torque switched off instead.

        Raises:
            DriverError: some joints could not be read and were left without torque (the
                message names them), or the port is gone.
        """
        with self._lock:
            self._motion.cancel()
            outcome = stop_servos(self.bus, self.ids)
            for index, joint in enumerate(self.joints):
                ticks = outcome.held_ticks.get(joint.servo_id)
                if ticks is not None:
                    self._positions[index] = joint.to_rad(ticks)
                    self._velocities[index] = 0.0
            self._limp |= set(outcome.limp)  # torque stays off until the next goal
            if outcome.limp:
                names = ", ".join(self._names[i] for i in outcome.limp)
                raise DriverError(
                    f"{names} did not answer; torque switched off to stop them", device="arm"
                )

    def close(self) -> None:
        if self._streamer is not None:
            self._streamer.stop()
            self._streamer = None
        self.bus.detach()

    # -- one control cycle --------------------------------------------------------------

    def update(self) -> None:
        """One cycle: sync read every joint, stream the next set-point when following."""
        with self._lock:
            self._read_feedback()
            setpoint = self._motion.setpoint(self.clock.now())
            if setpoint is not None:
                self._write_goal(setpoint)
            self._last_update_s = self.clock.now()
            self.cycles += 1

    def _poll(self, *, force: bool = False) -> None:
        if self._streamer is not None and not force:
            self._streamer.raise_error()
            return
        if force or self.clock.now() - self._last_update_s >= self.poll_period_s:
            self.update()

    def _read_feedback(self, *, check_alerts: bool = True) -> None:
        replies = self.bus.sync_read(self.ids, *FEEDBACK)
        if check_alerts:
            raise_on_alert(self.bus, self.ids, device="arm", names=self._names)
        for index, joint in enumerate(self.joints):
            raw = replies[joint.servo_id]
            velocity = int.from_bytes(raw[:4], "little", signed=True)
            ticks = int.from_bytes(raw[4:], "little", signed=True)
            self._positions[index] = joint.to_rad(ticks)
            self._velocities[index] = joint.velocity_radps(velocity)

    def _rearm(self) -> None:
        """Torque back on for servos a failed stop left limp, holding where they are now."""
        if not self._limp:
            return
        hold = {
            j.servo_id: le(j.to_ticks(float(q)), 4)
            for j, q in zip(self.joints, self._positions, strict=True)
            if j.servo_id in self._limp
        }
        self.bus.sync_write(ct.GOAL_POSITION.address, hold)
        self.bus.sync_write(ct.TORQUE_ENABLE.address, {i: b"\x01" for i in hold})
        self._limp = set()

    def _write_goal(self, positions: Sequence[float] | FloatArray) -> None:
        goal = {
            j.servo_id: le(j.to_ticks(float(q)), 4)
            for j, q in zip(self.joints, positions, strict=True)
        }
        self.bus.sync_write(ct.GOAL_POSITION.address, goal)

    def _check_goal(self, goal: FloatArray) -> None:
        if goal.shape != (len(self.joints),):
            raise LimitError(
                f"expected {len(self.joints)} joint positions, got {goal.shape}", device="arm"
            )
        for joint, value in zip(self.joints, goal, strict=True):
            if not np.isfinite(value) or not joint.within(float(value)):
                raise LimitError(
                    f"{joint.name} goal {value:.4f} rad outside "
                    f"[{joint.min_rad:.4f}, {joint.max_rad:.4f}]",
                    device="arm",
                    joint=joint.name,
                )

    def _guard(self) -> _StopOnError:
        return _StopOnError(self)


class _StopOnError:
    """Holds the arm's lock; on a driver error inside: cancel the goal, try to stop, re-raise."""

    def __init__(self, arm: DynamixelArm) -> None:
        self.arm = arm

    def __enter__(self) -> None:
        self.arm._lock.acquire()  # the streaming thread runs the cycle under it too

    def __exit__(self, kind: object, error: object, traceback: object) -> None:
        try:
            if isinstance(error, DriverError):
                self.arm._motion.cancel()
                with contextlib.suppress(DriverError):
                    self.arm.stop()
        finally:
            self.arm._lock.release()
