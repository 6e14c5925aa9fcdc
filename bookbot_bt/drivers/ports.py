"""Serial ports built from URLs (pyserial's ``serial_for_url``).

- ``serial:///dev/ttyUSB0?baud=1000000``: a local port; ``baud`` overrides the driver's rate.
- ``loop://``, ``socket://host:port``, ``rfc2217://``, ``spy://``...: pyserial's own handlers.
- ``emulator://NAME``: the pseudo-terminal of the in-process emulator registered as NAME
  (`bookbot_bt.drivers.emulators.registry`), opened like any real port.
- A bare path (``/dev/ttyUSB0``) is a local port too.
"""

from __future__ import annotations

from typing import cast
from urllib.parse import parse_qs, urlsplit

import serial

from bookbot_bt.drivers.errors import DriverError


def split_serial_url(url: str, baudrate: int) -> tuple[str, int]:
    """The port path (or pyserial URL) and baud rate a ``serial://`` URL names."""
    if not url.startswith("serial://"):
        return url, baudrate
    parts = urlsplit(url)
    path = parts.path or parts.netloc
    if not path:
        raise ValueError(f"no device path in {url!r}")
    query = parse_qs(parts.query)
    if "baud" in query:
        try:
            baudrate = int(query["baud"][-1])
        except ValueError as error:
            raise ValueError(f"baud must be an integer in {url!r}") from error
    return path, baudrate


def emulator_name(url: str) -> str | None:
    """NAME of an ``emulator://NAME`` URL, else None."""
    if not url.startswith("emulator://"):
        return None
    return urlsplit(url).netloc or urlsplit(url).path.strip("/")


def open_port(
    url: str, *, baudrate: int, timeout_s: float, device: str = "", write_timeout_s: float = 0.5
) -> serial.Serial:
    """Open the serial port a URL names; `DriverError` (naming ``device``) when it cannot."""
    name = emulator_name(url)
    try:
        if name is not None:
            from bookbot_bt.drivers.emulators.registry import lookup

            target = lookup(name).port_path
        else:
            target, baudrate = split_serial_url(url, baudrate)
        port = serial.serial_for_url(
            target,
            baudrate=baudrate,
            timeout=timeout_s,
            write_timeout=write_timeout_s,
            do_not_open=False,
        )
    except (serial.SerialException, OSError, ValueError, KeyError) as error:
        raise DriverError(f"cannot open {url}: {error}", device=device) from error
    # Every URL handler class is duck-compatible with serial.Serial (in_waiting, reset...).
    return cast("serial.Serial", port)
