"""The Dynamixel devices' sections of ``robot.yaml``, checked without touching a port.

`read_arm_settings` and `read_gripper_settings` turn ``devices.arm`` and
``devices.gripper`` into frozen settings or raise `ConfigError` naming the key; the
drivers' ``from_params`` build from them, and `validate_devices` runs them for
``bookbot devices check`` and before `build_drivers` opens anything.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bookbot_bt.drivers.gripper_geometry import FingerGeometry
from bookbot_bt.drivers.joints import JointSpec, joints_from_params
from bookbot_bt.drivers.params import Params

#: Keys of a Dynamixel bus, allowed in the arm's and the gripper's sections.
BUS_KEYS = ("baudrate", "timeout_s", "retries")
ARM_KEYS = (
    *BUS_KEYS,
    "joints",
    "max_velocity_radps",
    "goal_tolerance_rad",
    "settle_timeout_s",
    "poll_period_s",
    "stream_hz",
)
GRIPPER_KEYS = (
    *BUS_KEYS,
    "id",
    "direction",
    "closed_ticks",
    "pinion_radius_m",
    "min_width_m",
    "max_width_m",
    "torque_constant_nm_per_a",
    "max_current_ma",
    "max_force_n",
    "contact_fraction",
    "width_tolerance_m",
    "motion_timeout_s",
    "poll_period_s",
)
#: Servo ids a Protocol 2.0 bus can address (253 and up are reserved, 254 broadcast).
MAX_SERVO_ID = 252


@dataclass(frozen=True)
class BusSettings:
    """The serial line of a Dynamixel bus."""

    baudrate: int
    timeout_s: float
    retries: int


@dataclass(frozen=True)
class ArmSettings:
    """A checked ``devices.arm`` section."""

    joints: tuple[JointSpec, ...]
    goal_tolerance_rad: float
    settle_timeout_s: float
    poll_period_s: float
    stream_hz: float


@dataclass(frozen=True)
class GripperSettings:
    """A checked ``devices.gripper`` section."""

    servo_id: int
    geometry: FingerGeometry
    max_current_ma: float
    max_force_n: float
    contact_fraction: float
    width_tolerance_m: float
    motion_timeout_s: float
    poll_period_s: float


def read_bus_settings(params: Params) -> BusSettings:
    """The bus keys of a device section (``baudrate``, ``timeout_s``, ``retries``)."""
    return BusSettings(
        baudrate=params.integer("baudrate", 1_000_000, min_value=9600, max_value=10_500_000),
        timeout_s=params.number("timeout_s", 0.05, positive=True, max_value=10.0),
        retries=params.integer("retries", 2, min_value=0, max_value=10),
    )


def read_arm_settings(params: Mapping[str, Any], *, source: str = "") -> ArmSettings:
    """Check ``devices.arm``; `ConfigError` names the first bad key."""
    checked = Params(params, prefix="devices.arm", source=source)
    checked.reject_unknown(ARM_KEYS)
    read_bus_settings(checked)
    velocity = checked.number("max_velocity_radps", 1.0, positive=True)
    return ArmSettings(
        joints=joints_from_params(checked, default_velocity_radps=velocity),
        goal_tolerance_rad=checked.number("goal_tolerance_rad", 0.01, positive=True),
        settle_timeout_s=checked.number("settle_timeout_s", 1.0, positive=True),
        poll_period_s=checked.number("poll_period_s", 0.0, min_value=0.0),
        stream_hz=checked.number("stream_hz", 0.0, min_value=0.0, max_value=1000.0),
    )


def read_gripper_settings(params: Mapping[str, Any], *, source: str = "") -> GripperSettings:
    """Check ``devices.gripper``; `ConfigError` names the first bad key."""
    p = Params(params, prefix="devices.gripper", source=source)
    p.reject_unknown(GRIPPER_KEYS)
    read_bus_settings(p)
    geometry = FingerGeometry(
        pinion_radius_m=p.number("pinion_radius_m", 0.012, positive=True),
        min_width_m=p.number("min_width_m", 0.0, min_value=0.0),
        max_width_m=p.number("max_width_m", 0.08, positive=True),
        closed_ticks=p.integer("closed_ticks", 2048, min_value=0, max_value=4095),
        direction=p.direction("direction"),
        torque_constant_nm_per_a=p.number("torque_constant_nm_per_a", 1.8, positive=True),
    )
    if geometry.max_width_m <= geometry.min_width_m:
        raise p.error("max_width_m", f"must be > min_width_m ({geometry.min_width_m})")
    if not 0 <= geometry.ticks(geometry.max_width_m) <= 4095:
        raise p.error("max_width_m", "the fully open fingers lie outside one servo turn")
    return GripperSettings(
        servo_id=p.integer("id", min_value=0, max_value=MAX_SERVO_ID),
        geometry=geometry,
        max_current_ma=p.number("max_current_ma", 1000.0, positive=True),
        max_force_n=p.number("max_force_n", 40.0, positive=True),
        contact_fraction=p.number("contact_fraction", 0.8, positive=True, max_value=1.0),
        width_tolerance_m=p.number("width_tolerance_m", 0.001, positive=True),
        motion_timeout_s=p.number("motion_timeout_s", 3.0, positive=True),
        poll_period_s=p.number("poll_period_s", 0.0, min_value=0.0),
    )
