"""Check every device section of a robot config before any port is opened.

`validate_devices` is the one validation that ``bookbot run`` (through `build_drivers`)
and ``bookbot devices check`` share: URL schemes, each driver's own keys, and the servo
ids of each bus. Ids on one Dynamixel bus must be distinct across every device on it
(the arm's joints and the gripper), each within 0..252; a clash names both owners:

    robot.yaml: devices.gripper.id: id 1 is also devices.arm.joints.j1.id on the bus
    serial:///dev/ttyUSB0 (ids on one bus must be distinct)
"""

from __future__ import annotations

from typing import TYPE_CHECKING
from urllib.parse import urlsplit

from bookbot_bt.drivers.camera import check_camera_params
from bookbot_bt.drivers.laser import check_laser_params
from bookbot_bt.drivers.odrive.base_settings import read_base_settings
from bookbot_bt.drivers.params import Params
from bookbot_bt.drivers.settings import read_arm_settings, read_bus_settings, read_gripper_settings
from bookbot_bt.errors import ConfigError

if TYPE_CHECKING:
    from bookbot_bt.config import RobotConfig

SERIAL_SCHEMES = ("serial", "loop", "socket", "rfc2217", "spy", "alt", "hwgrep", "emulator")


def port_of(url: str) -> str:
    """The port a device URL opens, without options (``?baud=...`` names the same port)."""
    parts = urlsplit(url)
    return f"{parts.scheme}://{parts.netloc}{parts.path}"


def validate_devices(config: RobotConfig) -> None:
    """Raise `ConfigError` (file and key) for the first device section that is wrong."""
    devices = config.devices
    sim = sorted(name for name, device in devices.items() if device.scheme == "sim")
    if sim:
        others = sorted(set(devices) - set(sim))
        if others:
            raise ConfigError(
                f"sim:// devices ({', '.join(sim)}) cannot mix with real ones; "
                "make every device sim:// or none",
                source=config.source,
                key=f"devices.{others[0]}.url",
            )
        return
    source = config.source
    serial_devices = (("arm", "a Dynamixel bus"), ("gripper", "a Dynamixel bus"))
    for name, needs in (*serial_devices, ("base", "the ODrive base")):
        if devices[name].scheme not in SERIAL_SCHEMES:
            raise ConfigError(
                f"{needs} needs a serial URL, got {devices[name].url!r}",
                source=source,
                key=f"devices.{name}.url",
            )
    if devices["laser"].scheme not in (*SERIAL_SCHEMES, "gpio", "file"):
        raise ConfigError(
            f"the laser needs a serial or gpio URL, got {devices['laser'].url!r}",
            source=source,
            key="devices.laser.url",
        )
    arm = read_arm_settings(devices["arm"].params, source=source)
    gripper = read_gripper_settings(devices["gripper"].params, source=source)
    for name in ("arm", "gripper"):
        read_bus_settings(Params(devices[name].params, prefix=f"devices.{name}", source=source))
    read_base_settings(devices["base"].params, source=source)
    check_laser_params(devices["laser"].url, devices["laser"].params, source=source)
    check_camera_params(devices["camera"].params, source=source)
    owners: dict[str, dict[int, str]] = {}
    for joint in arm.joints:
        bus = owners.setdefault(port_of(devices["arm"].url), {})
        bus[joint.servo_id] = f"devices.arm.joints.{joint.name}.id"
    gripper_bus = port_of(devices["gripper"].url)
    other = owners.get(gripper_bus, {}).get(gripper.servo_id)
    if other is not None:
        raise ConfigError(
            f"id {gripper.servo_id} is also {other} on the bus {gripper_bus} "
            "(ids on one bus must be distinct)",
            source=source,
            key="devices.gripper.id",
        )
    base_port = port_of(devices["base"].url)
    for name in ("arm", "gripper"):
        if port_of(devices[name].url) == base_port and not base_port.startswith("loop:"):
            raise ConfigError(
                f"the ODrive base cannot share the port of devices.{name} ({base_port}): "
                "one port speaks one protocol",
                source=source,
                key="devices.base.url",
            )
