"""`bookbot devices check`: ping every configured device without moving anything.

Servos are pinged and read (model, firmware, present position, hardware error status)
with torque left as it is; ODrive axes report their firmware, state, position and error;
the laser line is opened and left off; the camera gives one frame. Each finding is a
`DeviceRow`; a device that does not answer gets a row whose ``errors`` says so.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.config import RobotConfig
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.params import Params


@dataclass(frozen=True)
class DeviceRow:
    """What one device (or one servo or axis of it) answered."""

    device: str
    name: str
    id: str
    model: str = ""
    firmware: str = ""
    position: str = ""
    errors: str = "none"

    @property
    def ok(self) -> bool:
        return self.errors == "none"

    def as_dict(self) -> dict[str, str]:
        return asdict(self)


COLUMNS = ("device", "name", "id", "model", "firmware", "position", "errors")


def format_table(rows: list[DeviceRow]) -> str:
    """The rows as an aligned text table."""
    cells = [list(COLUMNS)] + [[getattr(row, c) for c in COLUMNS] for row in rows]
    widths = [max(len(line[i]) for line in cells) for i in range(len(COLUMNS))]
    lines = ["  ".join(v.ljust(w) for v, w in zip(line, widths, strict=True)) for line in cells]
    return "\n".join(line.rstrip() for line in lines)


def check_devices(config: RobotConfig, clock: Clock | None = None) -> list[DeviceRow]:
    """One row per servo, axis and device of ``config``."""
    clock = clock if clock is not None else WallClock()
    if config.simulated:
        return [DeviceRow(name, name, "-", "simulation") for name in config.devices]
    rows: list[DeviceRow] = []
    with _emulators(config, clock):
        rows += _check_servos(config)
        rows += _check_base(config)
        rows += _check_laser(config)
        rows += _check_camera(config, clock)
    return rows


@contextlib.contextmanager
def _emulators(config: RobotConfig, clock: Clock) -> Iterator[None]:
    """Start the emulators that ``emulator://`` URLs name and nobody runs yet."""
    from bookbot_bt.drivers.emulators.registry import is_registered, start_odrive, start_servo_bus
    from bookbot_bt.drivers.factory import servo_ids
    from bookbot_bt.drivers.ports import emulator_name

    stops: list[Callable[[], None]] = []
    try:
        for device in ("arm", "gripper", "base"):
            url = config.devices[device].url
            name = emulator_name(url)
            if name is None or is_registered(name):
                continue
            if device == "base":
                stops.append(start_odrive(name, clock=clock).stop)
                continue
            ids = [
                i
                for other in ("arm", "gripper")
                if config.devices[other].url == url
                for i in servo_ids(config.devices[other].params)
            ]
            stops.append(start_servo_bus(name, ids, clock=clock).stop)
        yield
    finally:
        for stop in stops:
            stop()


def _servo_names(config: RobotConfig, url: str) -> list[tuple[str, str, int]]:
    named: list[tuple[str, str, int]] = []
    arm = config.devices["arm"]
    if arm.url == url:
        joints = Params(arm.params, prefix="devices.arm", source=config.source).section("joints")
        for joint in joints.names():
            named.append(("arm", joint, joints.section(joint).integer("id")))
    gripper = config.devices["gripper"]
    if gripper.url == url:
        params = Params(gripper.params, prefix="devices.gripper", source=config.source)
        named.append(("gripper", "fingers", params.integer("id")))
    return named


def _check_servos(config: RobotConfig) -> list[DeviceRow]:
    from bookbot_bt.drivers.dynamixel import control_table as ct
    from bookbot_bt.drivers.dynamixel.bus import DynamixelBus

    rows = []
    for url in dict.fromkeys(config.devices[name].url for name in ("arm", "gripper")):
        owner = "arm" if config.devices["arm"].url == url else "gripper"
        section = config.devices[owner].params
        params = Params(section, prefix=f"devices.{owner}", source=config.source)
        try:
            bus = DynamixelBus(
                url,
                baudrate=params.integer("baudrate", 1_000_000),
                timeout_s=params.number("timeout_s", 0.05, positive=True),
                retries=params.integer("retries", 2, min_value=0),
                device=owner,
            )
        except DriverError as error:
            named = _servo_names(config, url)
            rows += [DeviceRow(d, n, str(i), errors=_short(error)) for d, n, i in named]
            continue
        try:
            for device, name, servo_id in _servo_names(config, url):
                try:
                    model, firmware = bus.ping_info(servo_id)
                    raw = bus.read(servo_id, ct.PRESENT_POSITION.address, 4)
                    ticks = int.from_bytes(raw, "little", signed=True)
                    bits = bus.read(servo_id, ct.HARDWARE_ERROR_STATUS.address, 1)[0]
                except DriverError as error:
                    rows.append(DeviceRow(device, name, str(servo_id), errors=_short(error)))
                    continue
                model_name = ct.MODEL_NAMES.get(model, "Dynamixel")
                rows.append(
                    DeviceRow(
                        device,
                        name,
                        str(servo_id),
                        f"{model_name} ({model})",
                        str(firmware),
                        f"{ticks} ticks",
                        ct.describe_hardware_error(bits),
                    )
                )
        finally:
            bus.close()
    return rows


def _check_base(config: RobotConfig) -> list[DeviceRow]:
    from bookbot_bt.drivers.odrive import protocol as od
    from bookbot_bt.drivers.odrive.client import ODriveClient

    device = config.devices["base"]
    params = Params(device.params, prefix="devices.base", source=config.source)
    axes = []
    for side, default in (("left", 0), ("right", 1)):
        axes.append((side, params.section(side, required=False).integer("axis", default)))
    try:
        client = ODriveClient(
            device.url,
            baudrate=params.integer("baudrate", 115_200),
            timeout_s=params.number("timeout_s", 0.05, positive=True),
            checksum=params.boolean("checksum", True),
        )
    except DriverError as error:
        return [DeviceRow("base", s, f"axis{a}", errors=_short(error)) for s, a in axes]
    rows = []
    try:
        try:
            version = ".".join(
                str(int(client.read_number(f"fw_version_{part}")))
                for part in ("major", "minor", "revision")
            )
            hardware = ".".join(
                str(int(client.read_number(f"hw_version_{part}"))) for part in ("major", "minor")
            )
        except DriverError as error:
            return [DeviceRow("base", s, f"axis{a}", errors=_short(error)) for s, a in axes]
        for side, axis in axes:
            try:
                position, _ = od.parse_feedback(client.request(od.feedback(axis)))
                bits = int(client.read_number(f"axis{axis}.error"))
            except (DriverError, od.ReplyError) as error:
                rows.append(DeviceRow("base", side, f"axis{axis}", errors=_short(error)))
                continue
            rows.append(
                DeviceRow(
                    "base",
                    side,
                    f"axis{axis}",
                    f"ODrive v{hardware}",
                    version,
                    f"{position:.3f} turns",
                    od.describe_axis_error(bits),
                )
            )
    finally:
        client.close()
    return rows


def _check_laser(config: RobotConfig) -> list[DeviceRow]:
    from bookbot_bt.drivers.laser import laser_from_params

    device = config.devices["laser"]
    try:
        laser = laser_from_params(device.url, device.params, source=config.source)
    except DriverError as error:
        return [DeviceRow("laser", "projector", "-", errors=_short(error))]
    kind = type(laser).__name__
    laser.close()
    return [DeviceRow("laser", "projector", "-", kind, "", "off")]


def _check_camera(config: RobotConfig, clock: Clock) -> list[DeviceRow]:
    from bookbot_bt.drivers.camera import camera_from_params

    device = config.devices["camera"]
    try:
        camera = camera_from_params(device.url, device.params, source=config.source, clock=clock)
        try:
            frame = camera.capture()
        finally:
            camera.close()
    except DriverError as error:
        return [DeviceRow("camera", "hand", "-", errors=_short(error))]
    rows, cols = frame.image.shape[:2]
    return [DeviceRow("camera", "hand", "-", f"{type(camera).__name__} {cols}x{rows}")]


def _short(error: BaseException) -> str:
    """An error message without its device prefix (the row names the device)."""
    head, _, rest = str(error).partition(": ")
    return rest if rest and head.isidentifier() else str(error)
