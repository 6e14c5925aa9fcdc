"""The two-finger gripper: one X-series servo in current-based position mode.

The servo's goal current bounds the squeeze: `open_to` moves at the full current limit,
`grasp` closes toward the narrowest opening with the current that makes ``force_n`` and
stops on contact, where the present current rises to that bound while the fingers stand
still. "Holding" is exactly that: the current at the grasp's bound, the fingers apart. As
for the arm, the bounded I/O happens when polled: `status()`, `width()` and `holding()`
each read present current, velocity and position in one read (addresses 126..135) unless
one ran less than ``poll_period_s`` ago.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping
from typing import Any

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.dynamixel.health import raise_on_alert
from bookbot_bt.drivers.dynamixel.packet import le
from bookbot_bt.drivers.dynamixel.stop import read_present_ticks
from bookbot_bt.drivers.errors import DriverError, LimitError
from bookbot_bt.drivers.gripper_geometry import FingerGeometry
from bookbot_bt.drivers.interfaces import DONE, IDLE, RUNNING, GoalStatus, Gripper, failed
from bookbot_bt.drivers.settings import GRIPPER_KEYS as GRIPPER_KEYS  # re-exported (docs test)
from bookbot_bt.drivers.settings import read_gripper_settings

#: Present current (126, 2), present velocity (128, 4), present position (132, 4).
FEEDBACK = (ct.PRESENT_CURRENT.address, 10)


class DynamixelGripper(Gripper):
    """`Gripper` over one servo; widths in metres, forces in newtons."""

    def __init__(
        self,
        bus: DynamixelBus,
        servo_id: int,
        geometry: FingerGeometry,
        *,
        clock: Clock | None = None,
        max_current_ma: float = 1000.0,
        max_force_n: float = 40.0,
        contact_fraction: float = 0.8,
        width_tolerance_m: float = 0.001,
        motion_timeout_s: float = 3.0,
        poll_period_s: float = 0.0,
    ) -> None:
        self.bus = bus
        self.servo_id = servo_id
        self.geometry = geometry
        self.clock: Clock = clock if clock is not None else WallClock()
        self.max_current_ma = max_current_ma
        self.max_force_n = max_force_n
        self.contact_fraction = contact_fraction
        self.width_tolerance_m = width_tolerance_m
        self.motion_timeout_s = motion_timeout_s
        self.poll_period_s = poll_period_s
        self._goal: str | None = None  # "open" or "grasp"
        self._goal_width_m = 0.0
        self._bound_ma = max_current_ma
        self._deadline_s = 0.0
        self._result: GoalStatus | None = None
        self._current_ma = 0.0
        self._velocity_raw = 0
        self._width_m = 0.0
        self._last_read_s = float("-inf")
        self._limp = False  # a failed stop switched torque off
        bus.attach()
        self._start()

    @classmethod
    def from_params(
        cls,
        bus: DynamixelBus,
        params: Mapping[str, Any],
        *,
        source: str = "",
        clock: Clock | None = None,
    ) -> DynamixelGripper:
        """A gripper from its ``devices.gripper`` section (docs/drivers.md)."""
        settings = read_gripper_settings(params, source=source)
        return cls(
            bus,
            settings.servo_id,
            settings.geometry,
            clock=clock,
            max_current_ma=settings.max_current_ma,
            max_force_n=settings.max_force_n,
            contact_fraction=settings.contact_fraction,
            width_tolerance_m=settings.width_tolerance_m,
            motion_timeout_s=settings.motion_timeout_s,
            poll_period_s=settings.poll_period_s,
        )

    def _start(self) -> None:
        """Current-based position mode (torque off to write it), hold, torque on."""
        device_id = self.servo_id
        self.bus.ping(device_id)
        self.bus.write(device_id, ct.TORQUE_ENABLE.address, b"\x00")
        self.bus.write(
            device_id, ct.OPERATING_MODE.address, bytes((ct.MODE_CURRENT_BASED_POSITION,))
        )
        self._read()
        self._write_current(self.max_current_ma)
        self.bus.write(
            device_id, ct.GOAL_POSITION.address, le(self.geometry.ticks(self._width_m), 4)
        )
        self.bus.write(device_id, ct.TORQUE_ENABLE.address, b"\x01")

    # -- the Gripper interface ----------------------------------------------------------

    def open_to(self, width_m: float) -> None:
        g = self.geometry
        if not g.min_width_m <= width_m <= g.max_width_m:
            raise LimitError(
                f"opening {width_m:.4f} m outside [{g.min_width_m:.4f}, {g.max_width_m:.4f}]",
                device="gripper",
            )
        with self._guard():
            self._write_current(self.max_current_ma)
            self._send_goal("open", width_m, self.max_current_ma)

    def grasp(self, *, force_n: float = 10.0) -> None:
        if not 0 < force_n <= self.max_force_n:
            raise LimitError(
                f"grasp force {force_n:g} N outside (0, {self.max_force_n:g}]", device="gripper"
            )
        bound = min(self.geometry.current_ma(force_n), self.max_current_ma)
        with self._guard():
            self._write_current(bound)
            self._send_goal("grasp", self.geometry.min_width_m, bound)

    def status(self) -> GoalStatus:
        if self._goal is None:
            return IDLE
        if self._result is not None:
            return self._result
        with self._guard():
            self._poll()
        now = self.clock.now()
        at_goal = abs(self._width_m - self._goal_width_m) <= self.width_tolerance_m
        if (self._goal == "grasp" and self._in_contact()) or at_goal:
            self._result = DONE
        elif now > self._deadline_s:
            self._result = failed(
                f"fingers at {self._width_m * 1000:.1f} mm, goal {self._goal_width_m * 1000:.1f}"
                f" mm, after {self.motion_timeout_s:g} s (timed out)"
            )
        else:
            return RUNNING
        return self._result

    def width(self) -> float:
        with self._guard():
            self._poll()
        return self._width_m

    def holding(self) -> bool:
        with self._guard():
            self._poll()
        return self._goal == "grasp" and self._in_contact()

    def stop(self) -> None:
        """Cancel the goal and hold the fingers where they are now (docs/drivers.md).

        The hold is the present position read now (with retries), never an older one. When
        the servo cannot be read, fingers squeezing a book (a grasp in contact) keep their
        current-bounded squeeze, since letting go would drop it; otherwise torque goes off.

        Raises:
            DriverError: the servo could not be read (the message says what was done).
        """
        squeezing = self._goal == "grasp" and self._in_contact()
        self._goal = None
        self._result = None
        present = read_present_ticks(self.bus, [self.servo_id])
        ticks = present.get(self.servo_id)
        if ticks is not None:
            self._width_m = self.geometry.width_m(ticks)
            self.bus.sync_write(ct.GOAL_POSITION.address, {self.servo_id: le(ticks, 4)})
            return
        if squeezing:
            raise DriverError(
                "did not answer; the fingers keep squeezing the book at the grasp's current",
                device="gripper",
            )
        self.bus.sync_write(ct.TORQUE_ENABLE.address, {self.servo_id: b"\x00"})
        self._limp = True
        raise DriverError("did not answer; torque switched off to stop it", device="gripper")

    def close(self) -> None:
        self.bus.detach()

    # -- I/O ----------------------------------------------------------------------------

    def _in_contact(self) -> bool:
        apart = self._width_m > self.geometry.min_width_m + self.width_tolerance_m
        squeezing = abs(self._current_ma) >= self.contact_fraction * self._bound_ma
        return apart and squeezing and abs(self._velocity_raw) <= 2

    def _send_goal(self, kind: str, width_m: float, bound_ma: float) -> None:
        if self._limp:  # torque back on, holding where the fingers are now
            self._read(check_alerts=False)
            hold = le(self.geometry.ticks(self._width_m), 4)
            self.bus.write(self.servo_id, ct.GOAL_POSITION.address, hold)
            self.bus.write(self.servo_id, ct.TORQUE_ENABLE.address, b"\x01")
            self._limp = False
        self._goal, self._goal_width_m, self._bound_ma = kind, width_m, bound_ma
        self._result = None
        self._deadline_s = self.clock.now() + self.motion_timeout_s
        ticks = self.geometry.ticks(width_m)
        self.bus.write(self.servo_id, ct.GOAL_POSITION.address, le(ticks, 4))

    def _write_current(self, current_ma: float) -> None:
        raw = max(1, round(current_ma / ct.CURRENT_UNIT_MA))
        self.bus.write(self.servo_id, ct.GOAL_CURRENT.address, le(raw, 2))

    def _poll(self) -> None:
        if self.clock.now() - self._last_read_s >= self.poll_period_s:
            self._read()

    def _read(self, *, check_alerts: bool = True) -> None:
        raw = self.bus.read(self.servo_id, *FEEDBACK)
        if check_alerts:
            raise_on_alert(self.bus, [self.servo_id], device="gripper", names={})
        self._current_ma = int.from_bytes(raw[0:2], "little", signed=True) * ct.CURRENT_UNIT_MA
        self._velocity_raw = int.from_bytes(raw[2:6], "little", signed=True)
        self._width_m = self.geometry.width_m(int.from_bytes(raw[6:10], "little", signed=True))
        self._last_read_s = self.clock.now()

    def _guard(self) -> contextlib.AbstractContextManager[None]:
        return _stop_on_error(self)


@contextlib.contextmanager
def _stop_on_error(gripper: DynamixelGripper) -> Any:
    """On a driver error inside the block: try to stop, then re-raise."""
    try:
        yield
    except DriverError:
        with contextlib.suppress(DriverError):
            gripper.stop()
        raise
