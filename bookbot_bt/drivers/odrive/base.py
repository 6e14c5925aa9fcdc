"""The wheeled base: two ODrive axes driving a differential base along lines.

Polled like the arm: each `status()`, `odometry()` or `velocity()` runs one control cycle
unless one ran less than ``poll_period_s`` ago on the clock. A cycle reads both wheels
(``f AXIS``) and both axis errors (``r axisN.error``), integrates the odometry, asks the
`LineFollower` for a speed and turn rate, sends the wheel velocities (``v AXIS VEL``) and
feeds both watchdogs (``u AXIS``). The ODrive's own watchdog stops the wheels when nobody
polls. A goal FAILS when not reached within its expected time plus ``timeout_margin_s``;
an axis error raises `HardwareFault` (the axis and its error bits) after a stop.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, NoReturn

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.errors import DriverError, HardwareFault, LimitError
from bookbot_bt.drivers.interfaces import (
    DONE,
    IDLE,
    RUNNING,
    GoalStatus,
    MobileBase,
    Pose2D,
    failed,
)
from bookbot_bt.drivers.line_follower import FollowerGains, LineFollower
from bookbot_bt.drivers.odometry import DiffDriveOdometry
from bookbot_bt.drivers.odrive import protocol as od
from bookbot_bt.drivers.odrive.base_settings import Wheel, read_base_settings
from bookbot_bt.drivers.odrive.client import ODriveClient


class ODriveBase(MobileBase):
    """`MobileBase` over an `ODriveClient`; see the module docstring for the cycle."""

    def __init__(
        self,
        client: ODriveClient,
        *,
        wheel_radius_m: float,
        track_m: float,
        left: Wheel,
        right: Wheel,
        clock: Clock | None = None,
        initial_pose: Pose2D | None = None,
        max_speed_mps: float = 0.3,
        gains: FollowerGains | None = None,
        watchdog_timeout_s: float = 0.5,
        timeout_margin_s: float = 5.0,
        poll_period_s: float = 0.02,
    ) -> None:
        self.client = client
        self.left, self.right = left, right
        self.clock: Clock = clock if clock is not None else WallClock()
        self.max_speed_mps = max_speed_mps
        self.gains = gains if gains is not None else FollowerGains()
        self.watchdog_timeout_s = watchdog_timeout_s
        self.timeout_margin_s = timeout_margin_s
        self.poll_period_s = poll_period_s
        pose = initial_pose if initial_pose is not None else Pose2D(0.0, 0.0, 0.0)
        self._odometry = DiffDriveOdometry(wheel_radius_m, track_m, pose)
        self._follower: LineFollower | None = None
        self._result: GoalStatus | None = None
        self._deadline_s = self._start_s = self._expected_s = 0.0
        self._speeds = (0.0, 0.0)
        self._last_cycle_s = float("-inf")
        self.cycles = 0
        self._configure()
        self._cycle()

    @classmethod
    def from_params(
        cls, url: str, params: Mapping[str, Any], *, source: str = "", clock: Clock | None = None
    ) -> ODriveBase:
        """A base from its ``devices.base`` section (docs/drivers.md); opens ``url``."""
        settings = read_base_settings(params, source=source)
        port = settings.port
        client = ODriveClient(
            url,
            baudrate=port.baudrate,
            timeout_s=port.timeout_s,
            retries=port.retries,
            checksum=port.checksum,
        )
        try:
            return cls(
                client,
                wheel_radius_m=settings.wheel_radius_m,
                track_m=settings.track_m,
                left=settings.left,
                right=settings.right,
                clock=clock,
                initial_pose=settings.initial_pose,
                max_speed_mps=settings.max_speed_mps,
                gains=settings.gains,
                watchdog_timeout_s=settings.watchdog_timeout_s,
                timeout_margin_s=settings.timeout_margin_s,
                poll_period_s=settings.poll_period_s,
            )
        except BaseException:
            client.close()
            raise

    # -- the MobileBase interface -------------------------------------------------------

    def follow_path(
        self, waypoints: Sequence[Pose2D], *, speed_mps: float = 0.3, tolerance_m: float = 0.01
    ) -> None:
        if not waypoints:
            raise LimitError("no waypoints", device="base")
        if not 0 < speed_mps <= self.max_speed_mps + 1e-9:
            raise LimitError(
                f"speed {speed_mps:g} m/s outside (0, {self.max_speed_mps:g}]", device="base"
            )
        if tolerance_m <= 0:
            raise LimitError(f"tolerance {tolerance_m:g} m must be > 0", device="base")
        with self._guard():
            self._ensure_closed_loop()
            self._cycle()
            follower = LineFollower(
                self._odometry.pose,
                waypoints,
                speed_mps=speed_mps,
                tolerance_m=tolerance_m,
                gains=self.gains,
            )
            expected = follower.length_m / speed_mps + 2 * math.pi / self.gains.max_turn_radps
            self._start_s, self._expected_s = self.clock.now(), expected
            self._deadline_s = self.clock.now() + expected + self.timeout_margin_s
            self._follower, self._result = follower, None
            self._cycle(force=True)

    def status(self) -> GoalStatus:
        if self._follower is None:
            return self._result if self._result is not None else IDLE
        with self._guard():
            self._cycle()
        follower = self._goal()
        if follower is None:
            return self._result if self._result is not None else IDLE
        if follower.done:
            self._finish(DONE)
        elif self.clock.now() > self._deadline_s:
            pose = self._odometry.pose
            self._finish(
                failed(
                    f"{pose.distance_to(follower.goal):.3f} m from the goal "
                    f"{self.clock.now() - self._start_s:.1f} s after the start "
                    f"(expected {self._expected_s:.1f} s; timed out)"
                )
            )
        else:
            return RUNNING
        assert self._result is not None
        return self._result

    def odometry(self) -> Pose2D:
        with self._guard():
            self._cycle()
        return self._odometry.pose

    def velocity(self) -> tuple[float, float]:
        with self._guard():
            self._cycle()
        return self._odometry.body_speeds(*self._speeds)

    def stop(self) -> None:
        """Cancel the goal and command zero speed to both wheels (docs/drivers.md).

        A zero velocity is absolute, so no stale reading can make it move the base; each
        wheel is tried even when the other's command fails. When neither can be reached
        the ODrive's own watchdog (``watchdog_timeout_s``) stops the wheels.

        Raises:
            DriverError: naming the wheels that could not be told to stop.
        """
        self._follower = None
        self._result = None
        problems = []
        for wheel in (self.left, self.right):
            try:
                self.client.send(od.velocity(wheel.axis, 0.0))
            except DriverError as error:
                problems.append(f"axis{wheel.axis}: {error}")
        if problems:
            raise DriverError(
                f"stop not delivered ({'; '.join(problems)}); the ODrive watchdog stops the "
                f"wheels {self.watchdog_timeout_s:g} s after the last command",
                device="base",
            )

    def close(self) -> None:
        try:
            for wheel in (self.left, self.right):
                self.client.send(od.write_property(f"axis{wheel.axis}.requested_state", 1))
        except DriverError:
            pass
        finally:
            self.client.close()

    # -- the cycle ----------------------------------------------------------------------

    def _finish(self, result: GoalStatus) -> None:
        self._follower = None
        self._result = result
        for wheel in (self.left, self.right):
            self.client.send(od.velocity(wheel.axis, 0.0))

    def _configure(self) -> None:
        for wheel in (self.left, self.right):
            axis = f"axis{wheel.axis}"
            self.client.send(
                od.write_property(
                    f"{axis}.controller.config.control_mode", od.CONTROL_MODE_VELOCITY_CONTROL
                )
            )
            timeout = self.watchdog_timeout_s
            self.client.send(od.write_property(f"{axis}.config.watchdog_timeout", timeout))
            self.client.send(od.write_property(f"{axis}.config.enable_watchdog", timeout > 0))
        self._ensure_closed_loop()

    def _ensure_closed_loop(self) -> None:
        """Clear a watchdog trip, enter closed-loop control; `HardwareFault` on other errors."""
        for wheel in (self.left, self.right):
            axis = f"axis{wheel.axis}"
            state = self.client.read_number(f"{axis}.current_state")
            if state == od.AXIS_STATE_CLOSED_LOOP_CONTROL:
                continue
            error = int(self.client.read_number(f"{axis}.error"))
            if error & ~od.AXIS_ERROR_WATCHDOG_TIMER_EXPIRED:
                self._fault(wheel, error)
            if error:
                self.client.send(od.write_property(f"{axis}.error", 0))
            self.client.send(od.feed_watchdog(wheel.axis))
            self.client.send(
                od.write_property(f"{axis}.requested_state", od.AXIS_STATE_CLOSED_LOOP_CONTROL)
            )
            state = self.client.read_number(f"{axis}.current_state")
            if state != od.AXIS_STATE_CLOSED_LOOP_CONTROL:
                raise DriverError(
                    f"{axis} did not enter closed-loop control (state {state:g})", device="base"
                )

    def _goal(self) -> LineFollower | None:
        """The goal being driven to (a cycle may have cancelled it)."""
        return self._follower

    def _fault(self, wheel: Wheel, error: int) -> NoReturn:
        raise HardwareFault(
            f"axis{wheel.axis}: {od.describe_axis_error(error)}",
            device="base",
            device_id=wheel.axis,
            error_bits=error,
        )

    def _cycle(self, *, force: bool = False) -> None:
        now = self.clock.now()
        if not force and now - self._last_cycle_s < self.poll_period_s:
            return
        self._last_cycle_s = now
        self.cycles += 1
        readings = []
        for wheel in (self.left, self.right):
            try:
                position, speed = od.parse_feedback(self.client.request(od.feedback(wheel.axis)))
            except od.ReplyError as error:
                raise DriverError(str(error), device="base") from error
            readings.append((wheel.direction * position, wheel.direction * speed))
        for wheel in (self.left, self.right):
            bits = int(self.client.read_number(f"axis{wheel.axis}.error"))
            if self._follower is None:
                bits &= ~od.AXIS_ERROR_WATCHDOG_TIMER_EXPIRED  # standing still: harmless
            if bits:
                self._follower = None
                self._fault(wheel, bits)
        self._odometry.update(readings[0][0], readings[1][0])
        self._speeds = (readings[0][1], readings[1][1])
        follower = self._follower
        speed, turn = follower.command(self._odometry.pose) if follower is not None else (0.0, 0.0)
        left, right = self._odometry.wheel_speeds(speed, turn)
        for wheel, value in ((self.left, left), (self.right, right)):
            if follower is not None:
                self.client.send(od.velocity(wheel.axis, wheel.direction * value))
            self.client.send(od.feed_watchdog(wheel.axis))

    @contextlib.contextmanager
    def _guard(self) -> Iterator[None]:
        """On a driver error: cancel the goal, try to stop the wheels, re-raise."""
        try:
            yield
        except DriverError:
            self._follower = None
            with contextlib.suppress(DriverError):
                self.stop()
            raise
