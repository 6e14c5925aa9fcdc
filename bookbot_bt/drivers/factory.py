"""Build the robot's five devices from the robot config (``devices.NAME.url``, params).

``sim://`` devices come from the simulation (`.sim.build_sim_drivers`), all five or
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

import contextlib
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.interfaces import Device, DriverSet
from bookbot_bt.errors import ConfigError

if TYPE_CHECKING:
    from bookbot_bt.config import DeviceConfig, RobotConfig
    from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
    from bookbot_bt.drivers.interfaces import Arm, Camera, Gripper, LaserProjector, MobileBase
    from bookbot_bt.interrupt import Interrupt

DeviceT = TypeVar("DeviceT", bound=Device)
SERIAL_SCHEMES = ("serial", "loop", "socket", "rfc2217", "spy", "alt", "hwgrep", "emulator")
DYNAMIXEL_DEVICES = ("arm", "gripper")


def build_drivers(
    config: RobotConfig, clock: Clock | None = None, *, interrupt: Interrupt | None = None
) -> DriverSet:
    """The five devices of ``config``, opened and ready; `ConfigError` names a bad key.

    With ``interrupt``, a signal noted while the devices open ends the build after the
    device being opened: every device built so far is stopped and closed, the rest are
    never opened, and `Interrupted` is raised.
    """
    from bookbot_bt.drivers.validate import validate_devices

    validate_devices(config)  # every section checked before any port is opened
    clock = clock if clock is not None else WallClock()
    if config.devices["arm"].scheme == "sim":
        if interrupt is not None:
            interrupt.check("building the simulation")
        drivers = _build_sim(config, clock)
        if interrupt is not None and interrupt.pending:
            drivers.close_all()
            interrupt.check("building the simulation")
        return drivers
    return _Builder(config, clock, interrupt).build()


def _build_sim(config: RobotConfig, clock: Clock) -> DriverSet:
    """Delegate to `bookbot_bt.drivers.sim.build_sim_drivers` (imported only when needed)."""
    from bookbot_bt.drivers.sim import build_sim_drivers

    return build_sim_drivers(config, clock)


class _Builder:
    """Opens each device once, sharing a Dynamixel bus between devices on one URL."""

    def __init__(self, config: RobotConfig, clock: Clock, interrupt: Interrupt | None) -> None:
        self.config = config
        self.clock = clock
        self.interrupt = interrupt
        self.built: list[Device] = []
        self.buses: dict[str, DynamixelBus] = {}
        self.opened: list[Callable[[], None]] = []
        self.owned_emulators: dict[str, Callable[[], None]] = {}

    def device(self, name: str) -> DeviceConfig:
        return self.config.devices[name]

    def fail(self, name: str, message: str) -> ConfigError:
        return ConfigError(message, source=self.config.source, key=f"devices.{name}.url")

    def build(self) -> DriverSet:
        try:
            arm = self.opened_device("arm", self.arm)
            gripper = self.opened_device("gripper", self.gripper)
            base = self.opened_device("base", self.base)
            laser = self.opened_device("laser", self.laser)
            camera = self.opened_device("camera", self.camera)
            self.link(camera, laser)
        except BaseException:
            for device in reversed(self.built):  # stop what opened, then close it
                with contextlib.suppress(Exception):
                    device.stop()
            for close in reversed(self.opened):
                with contextlib.suppress(Exception):  # undo what opened; the first error matters
                    close()
            raise
        return DriverSet(base=base, arm=arm, gripper=gripper, camera=camera, laser=laser)

    def opened_device(self, name: str, build: Callable[[], DeviceT]) -> DeviceT:
        """Build one device, then obey a signal that arrived meanwhile."""
        if self.interrupt is not None:
            self.interrupt.check(f"opening devices.{name}")
        device = build()
        self.built.append(device)
        if self.interrupt is not None:
            self.interrupt.check(f"opening devices.{name}")
        return device

    # -- Dynamixel --------------------------------------------------------------------

    def bus(self, name: str) -> DynamixelBus:
        from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
        from bookbot_bt.drivers.params import Params
        from bookbot_bt.drivers.settings import read_bus_settings

        device = self.device(name)
        if device.scheme not in SERIAL_SCHEMES and "://" in device.url:
            raise self.fail(name, f"a Dynamixel bus needs a serial URL, got {device.url!r}")
        if device.url in self.buses:
            return self.buses[device.url]
        params = Params(device.params, prefix=f"devices.{name}", source=self.config.source)
        line = read_bus_settings(params)
        baudrate, timeout_s, retries = line.baudrate, line.timeout_s, line.retries
        if device.scheme == "emulator":
            self.ensure_servo_emulator(device.url)
        bus = DynamixelBus(
            device.url, baudrate=baudrate, timeout_s=timeout_s, retries=retries, device=name
        )
        if device.url in self.owned_emulators:
            bus.add_close_hook(self.owned_emulators[device.url])
        self.buses[device.url] = bus
        self.opened.append(bus.close)
        return bus

    def ensure_servo_emulator(self, url: str) -> None:
        from bookbot_bt.drivers.emulators.registry import is_registered, start_servo_bus
        from bookbot_bt.drivers.ports import emulator_name

        name = emulator_name(url) or "dynamixel"
        if is_registered(name):
            return
        ids: list[int] = []
        for device_name in DYNAMIXEL_DEVICES:
            device = self.device(device_name)
            if device.url == url:
                ids.extend(servo_ids(device.params))
        emulator = start_servo_bus(name, ids, clock=self.clock)
        self.opened.append(emulator.stop)
        self.owned_emulators[url] = emulator.stop

    def arm(self) -> Arm:
        from bookbot_bt.drivers.arm import DynamixelArm

        device = self.device("arm")
        bus = self.bus("arm")
        return DynamixelArm.from_params(
            bus, device.params, source=self.config.source, clock=self.clock
        )

    def gripper(self) -> Gripper:
        from bookbot_bt.drivers.gripper import DynamixelGripper

        device = self.device("gripper")
        bus = self.bus("gripper")
        return DynamixelGripper.from_params(
            bus, device.params, source=self.config.source, clock=self.clock
        )

    # -- the others -------------------------------------------------------------------

    def base(self) -> MobileBase:
        from bookbot_bt.drivers.odrive.base import ODriveBase

        device = self.device("base")
        if device.scheme not in SERIAL_SCHEMES:
            raise self.fail("base", f"the ODrive base needs a serial URL, got {device.url!r}")
        stop_emulator: Callable[[], None] | None = None
        if device.scheme == "emulator":
            from bookbot_bt.drivers.emulators.registry import is_registered, start_odrive
            from bookbot_bt.drivers.ports import emulator_name

            name = emulator_name(device.url) or "odrive"
            if not is_registered(name):
                stop_emulator = start_odrive(name, clock=self.clock).stop
                self.opened.append(stop_emulator)
        base = ODriveBase.from_params(
            device.url, device.params, source=self.config.source, clock=self.clock
        )
        if stop_emulator is not None:
            base.client.add_close_hook(stop_emulator)
        self.opened.append(base.close)
        return base

    def laser(self) -> LaserProjector:
        from bookbot_bt.drivers.laser import laser_from_params

        device = self.device("laser")
        if device.scheme not in (*SERIAL_SCHEMES, "gpio", "file"):
            raise self.fail("laser", f"the laser needs a serial or gpio URL, got {device.url!r}")
        laser = laser_from_params(device.url, device.params, source=self.config.source)
        self.opened.append(laser.close)
        return laser

    def camera(self) -> Camera:
        from bookbot_bt.drivers.camera import camera_from_params

        device = self.device("camera")
        camera = camera_from_params(
            device.url, device.params, source=self.config.source, clock=self.clock
        )
        self.opened.append(camera.close)
        return camera

    def link(self, camera: Camera, laser: LaserProjector) -> None:
        """Let the camera stamp each frame with the laser's state."""
        attach = getattr(camera, "attach_laser", None)
        if attach is not None:
            attach(laser)


def servo_ids(params: Mapping[str, Any]) -> list[int]:
    """The servo ids a device section names (the arm's joints or the gripper's id)."""
    ids: list[int] = []
    joints = params.get("joints")
    if isinstance(joints, Mapping):
        for joint in joints.values():
            if isinstance(joint, Mapping) and isinstance(joint.get("id"), int):
                ids.append(joint["id"])
    if isinstance(params.get("id"), int):
        ids.append(params["id"])
    return ids
