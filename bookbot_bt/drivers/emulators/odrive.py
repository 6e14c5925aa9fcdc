"""An emulated two-axis ODrive speaking the ASCII protocol on a pseudo-terminal.

Each axis has the properties a base driver touches (state, errors, control mode, watchdog,
encoder estimates). In closed-loop control the velocity follows ``v`` set-points with a
bounded acceleration and the position integrates it; an enabled watchdog that is not fed
(``u``) in time trips the axis to idle with the watchdog error. Replies carry a checksum
when the command did. `inject_error` sets an axis error (a motor fault) on demand.
"""

from __future__ import annotations

import threading
from typing import ClassVar

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.emulators.pty_server import PtyServer
from bookbot_bt.drivers.odrive import protocol as od

#: Acceleration of the emulated wheels in turns/s².
ACCELERATION_TURNS_S2 = 20.0


class ODriveAxis:
    """One motor axis: its properties and its motion."""

    def __init__(self, index: int) -> None:
        self.index = index
        self.props: dict[str, float] = {
            "current_state": od.AXIS_STATE_IDLE,
            "requested_state": 0,
            "error": 0,
            "controller.config.control_mode": 3,
            "controller.input_vel": 0.0,
            "config.enable_watchdog": 0,
            "config.watchdog_timeout": 0.0,
            "encoder.pos_estimate": 0.0,
            "encoder.vel_estimate": 0.0,
        }
        self.last_feed_s = 0.0

    @property
    def closed_loop(self) -> bool:
        return self.props["current_state"] == od.AXIS_STATE_CLOSED_LOOP_CONTROL

    def advance(self, dt_s: float, now_s: float) -> None:
        props = self.props
        timeout = props["config.watchdog_timeout"]
        if (
            self.closed_loop
            and props["config.enable_watchdog"]
            and timeout > 0
            and now_s - self.last_feed_s > timeout
        ):
            self.fault(od.AXIS_ERROR_WATCHDOG_TIMER_EXPIRED)
        target = props["controller.input_vel"] if self.closed_loop else 0.0
        velocity = props["encoder.vel_estimate"]
        step = ACCELERATION_TURNS_S2 * dt_s
        new_velocity = max(velocity - step, min(velocity + step, target))
        props["encoder.pos_estimate"] += 0.5 * (velocity + new_velocity) * dt_s
        props["encoder.vel_estimate"] = new_velocity

    def fault(self, bits: int) -> None:
        self.props["error"] = int(self.props["error"]) | bits
        self.props["current_state"] = od.AXIS_STATE_IDLE
        self.props["controller.input_vel"] = 0.0

    def request_state(self, state: int, now_s: float) -> None:
        self.props["requested_state"] = state
        if state == od.AXIS_STATE_CLOSED_LOOP_CONTROL and self.props["error"]:
            return  # an axis with an error refuses closed loop
        self.props["current_state"] = state
        self.last_feed_s = now_s
        if state != od.AXIS_STATE_CLOSED_LOOP_CONTROL:
            self.props["controller.input_vel"] = 0.0


class ODriveModel:
    """Two axes and the answers to command lines (no port)."""

    GLOBALS: ClassVar[dict[str, float]] = {
        "vbus_voltage": 24.0,
        "fw_version_major": 0,
        "fw_version_minor": 5,
        "fw_version_revision": 6,
        "hw_version_major": 3,
        "hw_version_minor": 6,
        "serial_number": 0x2061_3A5B_4E30,
    }

    def __init__(self, *, clock: Clock | None = None) -> None:
        self.clock: Clock = clock if clock is not None else WallClock()
        self.axes = (ODriveAxis(0), ODriveAxis(1))
        self.lock = threading.Lock()
        self._time_s = self.clock.now()
        self.commands: list[str] = []

    def advance(self) -> float:
        now = self.clock.now()
        dt = now - self._time_s
        if dt > 0:
            self._time_s = now
            for axis in self.axes:
                axis.advance(dt, now)
        return now

    def answer(self, line: bytes) -> bytes | None:
        """The reply line to ``line`` (None when the command has no reply)."""
        text, received = od.split_checksum(line)
        if received is not None and received != od.checksum(text):
            return None  # the firmware ignores a line with a bad checksum
        command = text.decode("ascii", errors="replace").strip()
        with self.lock:
            now = self.advance()
            self.commands.append(command)
            reply = self._answer(command.split(), now)
        if reply is None:
            return None
        body = reply.encode("ascii")
        if received is not None:  # as the firmware's respond(): "text*N", N over the text
            body += b"*" + str(od.checksum(body)).encode("ascii")
        return body + b"\r\n"

    def _axis(self, word: str) -> ODriveAxis | None:
        return self.axes[int(word)] if word in ("0", "1") else None

    def _answer(self, words: list[str], now: float) -> str | None:
        if not words:
            return None
        head, args = words[0], words[1:]
        if head == "v" and args:
            axis = self._axis(args[0])
            if axis is not None and len(args) >= 2 and axis.closed_loop:
                axis.props["controller.input_vel"] = float(args[1])
            return None
        if head == "f" and args:
            axis = self._axis(args[0])
            if axis is None:
                return "invalid motor"
            props = axis.props
            return f"{props['encoder.pos_estimate']:.6f} {props['encoder.vel_estimate']:.6f}"
        if head == "u" and args:
            axis = self._axis(args[0])
            if axis is not None:
                axis.last_feed_s = now
            return None
        if head == "r" and args:
            value = self._read(args[0])
            return "invalid property" if value is None else f"{value:g}"
        if head == "w" and len(args) >= 2:
            return self._write(args[0], float(args[1]), now)
        return "unknown command"

    def _split(self, name: str) -> tuple[ODriveAxis, str] | None:
        prefix, _, rest = name.partition(".")
        if prefix in ("axis0", "axis1") and rest:
            return self.axes[int(prefix[-1])], rest
        return None

    def _read(self, name: str) -> float | None:
        if name in self.GLOBALS:
            return float(self.GLOBALS[name])
        found = self._split(name)
        if found is None or found[1] not in found[0].props:
            return None
        return found[0].props[found[1]]

    def _write(self, name: str, value: float, now: float) -> str | None:
        found = self._split(name)
        if found is None or found[1] not in found[0].props:
            return "invalid property"
        axis, key = found
        if key == "requested_state":
            axis.request_state(int(value), now)
        elif key == "error":
            axis.props["error"] = int(value)
        elif key not in ("current_state", "encoder.pos_estimate", "encoder.vel_estimate"):
            axis.props[key] = value
        return None


class ODriveEmulator(PtyServer):
    """An `ODriveModel` behind a pseudo-terminal (`port_path`)."""

    def __init__(self, *, clock: Clock | None = None, name: str = "odrive") -> None:
        super().__init__(name)
        self.model = ODriveModel(clock=clock)
        self._reader = od.LineReader()
        self.faults.corrupt_at = -3  # the last checksum digit, before CR LF

    def inject_error(self, axis: int, bits: int) -> None:
        """Set error ``bits`` on ``axis`` (it drops to idle, as on a motor fault)."""
        with self.model.lock:
            self.model.axes[axis].fault(bits)

    def handle(self, data: bytes) -> list[bytes]:
        replies = []
        for line in self._reader.feed(data):
            reply = self.model.answer(line)
            if reply is not None:
                replies.append(reply)
        return replies
