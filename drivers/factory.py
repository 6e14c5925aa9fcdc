"""Build the robot's five devices from the robot config (``devices.NAME.url``, params).

``sim://`` devices come from the simulation (`drivers.sim.build_sim_drivers`), all five or
none. Every other URL names a real protocol over a port (docs/drivers.md):

=========  ===================================================  ============================
device     URLs                                                 driver
=========  ===================================================  ============================
arm        ``serial://``, ``loop://``, ``socket://``, ``emulator://``  `DynamixelArm`
gripper    same (may share the arm's bus: same URL, one port)   `DynamixelGripper`
base       same                                                 `ODriveBase`
laser      a serial URL (RTS line) or ``gpio:///sys/.../value``     `RtsLaser`, `GpioLaser`
camera     ``camera://0``, ``camera:///dev/video0``, a file, ``rtsp://``  `OpenCVCamera`
=========  ===================================================  ============================

``emulator://NAME`` opens the pseudo-terminal of the emulator registered as NAME; when none
is, the factory starts one for the device (an X-series bus holding the configured ids, a
two-axis ODrive, a loop port for the laser, a test-pattern camera) and stops it on close.
Heavy modules are imported inside the builders so that importing this module stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.errors import ConfigError
from drivers.interfaces import DriverSet

if TYPE_CHECKING:
    from bookbot_bt.config import RobotConfig

SERIAL_SCHEMES = ("serial", "loop", "socket", "rfc2217", "spy", "alt", "hwgrep", "emulator")
DYNAMIXEL_DEVICES = ("arm", "gripper")


def build_drivers(config: RobotConfig, clock: Clock | None = None) -> DriverSet:
    """The five devices of ``config``, opened and ready; `ConfigError` names a bad key."""
    clock = clock if clock is not None else WallClock()
    sim = [name for name, device in config.devices.items() if device.scheme == "sim"]
    if sim:
        others = sorted(set(config.devices) - set(sim))
        if others:
            raise ConfigError(
                f"sim:// devices ({', '.join(sorted(sim))}) cannot mix with real ones; "
                "make every device sim:// or none",
                source=config.source,
                key=f"devices.{others[0]}.url",
            )
        return _build_sim(config, clock)
    return _Builder(config, clock).build()


def _build_sim(config: RobotConfig, clock: Clock) -> DriverSet:
    """Delegate to `drivers.sim.build_sim_drivers` (imported only when needed)."""
    module = importlib.import_module("drivers.sim")
    drivers = module.build_sim_drivers(config, clock)
    if not isinstance(drivers, DriverSet):
        raise TypeError(f"drivers.sim.build_sim_drivers returned {type(drivers).__name__}")
    return drivers


class _Builder:
    """Opens each real device (arriving with the serial drivers)."""

    def __init__(self, config: RobotConfig, clock: Clock) -> None:
        self.config = config
        self.clock = clock

    def build(self) -> DriverSet:
        raise ConfigError(
            "real drivers are not built yet; use sim://",
            source=self.config.source,
            key="devices.arm.url",
        )
