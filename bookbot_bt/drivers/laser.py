"""The laser slit projector, switched by the RTS line of a serial adapter or a GPIO file.

- A serial URL (``serial:///dev/ttyUSB1``, ``loop://``, ``emulator://laser``): the RTS
  line drives the laser's enable input; RTS is set to "off" before the port opens, so the
  laser does not flash when the driver starts.
- ``gpio:///sys/class/gpio/gpio17/value`` (or ``file://``): writes ``1`` or ``0``.
``active_high: false`` inverts the line for drivers that enable on low.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import LaserProjector
from bookbot_bt.drivers.params import Params

LASER_KEYS = ("active_high", "line")


class RtsLaser(LaserProjector):
    """The laser on the RTS line of a serial port."""

    def __init__(self, url: str, *, active_high: bool = True) -> None:
        import serial

        from bookbot_bt.drivers.ports import split_serial_url

        self.url = url
        self.active_high = active_high
        self._on = False
        target = url
        if url.startswith("emulator://"):
            target = "loop://"  # an in-process port whose RTS line can be read back
        try:
            target, baudrate = split_serial_url(target, 9600)
            self.port = serial.serial_for_url(target, baudrate=baudrate, do_not_open=True)
            self.port.rts = not active_high  # off from the moment the port opens
            self.port.open()
        except (serial.SerialException, OSError, ValueError) as error:
            raise DriverError(f"cannot open {url}: {error}", device="laser") from error

    def set(self, on: bool) -> None:
        try:
            self.port.rts = on == self.active_high
        except (OSError, ValueError) as error:
            raise DriverError(
                f"cannot switch RTS of {self.url}: {error}", device="laser"
            ) from error
        self._on = on

    def is_on(self) -> bool:
        return self._on

    def close(self) -> None:
        try:
            if self.port.is_open:
                self.set(False)
        finally:
            self.port.close()


class GpioLaser(LaserProjector):
    """The laser on a GPIO line exported as a sysfs value file."""

    def __init__(self, path: str | Path, *, active_high: bool = True) -> None:
        self.path = Path(path)
        self.active_high = active_high
        self._on = False
        if not self.path.exists():
            raise DriverError(f"no GPIO value file {self.path}", device="laser")
        self.set(False)

    def set(self, on: bool) -> None:
        level = "1" if on == self.active_high else "0"
        try:
            self.path.write_text(level + "\n")
        except OSError as error:
            raise DriverError(
                f"cannot write {self.path}: {error.strerror}", device="laser"
            ) from error
        self._on = on

    def is_on(self) -> bool:
        return self._on

    def close(self) -> None:
        self.set(False)


def check_laser_params(url: str, params: Mapping[str, Any], *, source: str = "") -> bool:
    """Check a ``devices.laser`` section without opening anything; returns ``active_high``."""
    p = Params(params, prefix="devices.laser", source=source)
    p.reject_unknown(LASER_KEYS)
    active_high = p.boolean("active_high", True)
    gpio = url.split("://", 1)[0] in ("gpio", "file")
    p.string("line", "gpio" if gpio else "rts", choices=("gpio",) if gpio else ("rts",))
    return active_high


def laser_from_params(url: str, params: Mapping[str, Any], *, source: str = "") -> LaserProjector:
    """The laser a ``devices.laser`` section names (docs/drivers.md)."""
    active_high = check_laser_params(url, params, source=source)
    if url.split("://", 1)[0] in ("gpio", "file"):
        return GpioLaser(urlsplit(url).path, active_high=active_high)
    return RtsLaser(url, active_high=active_high)
