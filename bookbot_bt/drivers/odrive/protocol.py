"""ODrive's ASCII protocol as pure functions: commands out, reply lines in.

A command is one line, ``v 0 1.5 0`` (velocity of axis 0 in turns/s, torque feed-forward),
``f 0`` (feedback: position in turns and velocity in turns/s), ``r PROPERTY``,
``w PROPERTY VALUE`` or ``u 0`` (feed the watchdog). With a checksum the line ends in
``*N``, N the decimal XOR of every byte before the ``*``; the ODrive then answers
``TEXT*N`` with N over TEXT (firmware ``ascii_protocol.cpp``, ``respond``) and silently
drops a command whose checksum is wrong.
"""

from __future__ import annotations

from functools import reduce

#: Axis states (``axisN.current_state`` / ``requested_state``).
AXIS_STATE_IDLE = 1
AXIS_STATE_CLOSED_LOOP_CONTROL = 8
#: ``axisN.controller.config.control_mode`` for velocity control.
CONTROL_MODE_VELOCITY_CONTROL = 2
#: ``axisN.error`` bit set when the watchdog expired.
AXIS_ERROR_WATCHDOG_TIMER_EXPIRED = 0x800

AXIS_ERRORS = {
    0x001: "invalid state",
    0x040: "motor failed",
    0x100: "encoder failed",
    0x200: "controller failed",
    0x800: "watchdog timer expired",
    0x1000: "min endstop pressed",
    0x2000: "max endstop pressed",
    0x4000: "estop requested",
    0x20000: "homing without endstop",
    0x40000: "over temperature",
}


class ReplyError(ValueError):
    """A reply line that is not what was asked for (garbage, bad checksum, refusal)."""


class BadChecksum(ReplyError):
    """A reply whose ``*checksum`` does not match its text."""


def checksum(text: bytes) -> int:
    """XOR of every byte of ``text``."""
    return reduce(lambda acc, byte: acc ^ byte, text, 0)


def encode(command: str, *, with_checksum: bool = False) -> bytes:
    """The line that sends ``command``."""
    line = command.encode("ascii")
    if with_checksum:
        line += b" *" + str(checksum(line + b" ")).encode("ascii")
    return line + b"\n"


def split_checksum(line: bytes) -> tuple[bytes, int | None]:
    """The text of a line and its checksum (None when it carries none)."""
    star = line.rfind(b"*")
    if star < 0:
        return line.strip(), None
    digits = line[star + 1 :].strip()
    if not digits.isdigit():
        raise ReplyError(f"malformed checksum in {line!r}")
    return line[:star], int(digits)


def decode(line: bytes, *, with_checksum: bool = False) -> str:
    """The text of a reply line, its checksum checked (and required when ``with_checksum``)."""
    text, received = split_checksum(line)
    if received is None:
        if with_checksum:
            raise BadChecksum(f"reply {line!r} has no checksum")
        return text.decode("ascii", errors="replace").strip()
    expected = checksum(text)
    if received != expected:
        raise BadChecksum(f"reply {line!r}: checksum {received}, expected {expected}")
    return text.decode("ascii", errors="replace").strip()


def velocity(axis: int, turns_per_s: float, torque_ff_nm: float = 0.0) -> str:
    """``v AXIS VEL FF``: velocity set-point in turns/s."""
    return f"v {axis} {turns_per_s:.6g} {torque_ff_nm:.6g}"


def feedback(axis: int) -> str:
    """``f AXIS``: ask for position (turns) and velocity (turns/s)."""
    return f"f {axis}"


def read_property(name: str) -> str:
    """``r NAME``."""
    return f"r {name}"


def write_property(name: str, value: float | int | bool) -> str:
    """``w NAME VALUE``."""
    text = str(int(value)) if isinstance(value, bool) else f"{value:.6g}"
    return f"w {name} {text}"


def feed_watchdog(axis: int) -> str:
    """``u AXIS``: reset the axis's watchdog timer."""
    return f"u {axis}"


def parse_feedback(text: str) -> tuple[float, float]:
    """Position in turns and velocity in turns/s from the reply to ``f``."""
    parts = text.split()
    try:
        if len(parts) != 2:
            raise ValueError
        return float(parts[0]), float(parts[1])
    except ValueError as error:
        raise ReplyError(f"not a feedback reply: {text!r}") from error


def parse_number(text: str) -> float:
    """The value of a reply to ``r``."""
    try:
        return float(text)
    except ValueError as error:
        raise ReplyError(f"not a number: {text!r}") from error


def describe_axis_error(bits: int) -> str:
    """An axis error in words."""
    names = [name for bit, name in AXIS_ERRORS.items() if bits & bit]
    rest = bits & ~sum(AXIS_ERRORS)
    if rest:
        names.append(f"0x{rest:x}")
    return ", ".join(names) or "none"


class LineReader:
    """Splits a byte stream into lines (pure); a partial line waits for its end."""

    MAX_LINE = 256

    def __init__(self) -> None:
        self._buffer = bytearray()

    def clear(self) -> None:
        self._buffer.clear()

    def feed(self, data: bytes) -> list[bytes]:
        """The complete lines ``data`` finished (without their ``\\r\\n``)."""
        self._buffer += data
        lines: list[bytes] = []
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                if len(self._buffer) > self.MAX_LINE:
                    self._buffer.clear()  # no line is this long: garbage
                return lines
            line = bytes(self._buffer[:end]).rstrip(b"\r")
            del self._buffer[: end + 1]
            lines.append(line)
