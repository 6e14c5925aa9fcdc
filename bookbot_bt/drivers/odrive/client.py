"""An ODrive on a serial port from a URL, speaking the ASCII protocol (`protocol`).

`request` sends a command that draws a reply line and retries (``retries`` times) when
the reply is missing, garbled or fails its checksum; `send` sends one that draws none.
A lost port raises `DriverError`; persistent silence `DriverTimeout`; persistent bad
checksums `ChecksumError`. Calls are serialised by a lock.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable

import serial

from bookbot_bt.drivers.errors import ChecksumError, DriverError, DriverTimeout
from bookbot_bt.drivers.odrive import protocol as od
from bookbot_bt.drivers.ports import open_port

#: Replies that mean the ODrive refused the command.
REFUSALS = ("invalid property", "invalid motor", "unknown command", "invalid command format")


class ODriveClient:
    """The ASCII protocol over one port."""

    def __init__(
        self,
        url: str,
        baudrate: int = 115_200,
        timeout_s: float = 0.05,
        *,
        retries: int = 2,
        checksum: bool = True,
        device: str = "base",
    ) -> None:
        self.url = url
        self.timeout_s = timeout_s
        self.retries = retries
        self.checksum = checksum
        self.device = device
        self.retried = 0
        self._reader = od.LineReader()
        self._lock = threading.RLock()
        self._close_hooks: list[Callable[[], None]] = []
        self._port: serial.Serial | None = open_port(
            url, baudrate=baudrate, timeout_s=timeout_s, device=device
        )

    def send(self, command: str) -> None:
        """Send a command that has no reply (``v``, ``w``, ``u``)."""
        with self._lock:
            self._write(od.encode(command, with_checksum=self.checksum))

    def request(self, command: str) -> str:
        """Send a command and return its reply line (``f``, ``r``), retrying on faults."""
        line = od.encode(command, with_checksum=self.checksum)
        with self._lock:
            last: DriverError | None = None
            for attempt in range(self.retries + 1):
                self.retried += bool(attempt)
                try:
                    reply = self._attempt(line)
                except (DriverTimeout, ChecksumError) as error:
                    last = error
                    continue
                if reply in REFUSALS:
                    raise DriverError(f"{command!r} refused: {reply}", device=self.device)
                return reply
            assert last is not None
            raise last

    def read_number(self, name: str) -> float:
        """The value of property ``name``."""
        try:
            return od.parse_number(self.request(od.read_property(name)))
        except od.ReplyError as error:
            raise DriverError(f"{name}: {error}", device=self.device) from error

    def add_close_hook(self, hook: Callable[[], None]) -> None:
        """Call ``hook`` after the port is closed (an emulator to stop with it)."""
        self._close_hooks.append(hook)

    def close(self) -> None:
        """Close the port (idempotent)."""
        with self._lock:
            port, self._port = self._port, None
            if port is not None:
                with contextlib.suppress(serial.SerialException, OSError):
                    port.close()
            hooks, self._close_hooks = self._close_hooks, []
        for hook in hooks:
            hook()

    def _write(self, line: bytes) -> None:
        if self._port is None:
            raise DriverError(f"the port {self.url} is closed", device=self.device)
        try:
            self._port.write(line)
        except (serial.SerialException, OSError) as error:
            raise DriverError(f"port {self.url} lost: {error}", device=self.device) from error

    def _attempt(self, line: bytes) -> str:
        port = self._port
        if port is None:
            raise DriverError(f"the port {self.url} is closed", device=self.device)
        self._reader.clear()
        try:
            if port.in_waiting:
                port.reset_input_buffer()
        except (serial.SerialException, OSError) as error:
            raise DriverError(f"port {self.url} lost: {error}", device=self.device) from error
        self._write(line)
        deadline = time.monotonic() + self.timeout_s
        bad: od.ReplyError | None = None
        while time.monotonic() <= deadline:
            try:
                data = port.read(max(1, port.in_waiting))
            except (serial.SerialException, OSError) as error:
                raise DriverError(f"port {self.url} lost: {error}", device=self.device) from error
            for raw in self._reader.feed(data):
                try:
                    return od.decode(raw, with_checksum=self.checksum)
                except od.BadChecksum as error:
                    bad = error
                except od.ReplyError:
                    continue
            if not data:
                break
        if bad is not None:
            raise ChecksumError(str(bad), device=self.device)
        raise DriverTimeout(
            f"no reply to {line.decode().strip()!r} within {self.timeout_s:g} s", device=self.device
        )
