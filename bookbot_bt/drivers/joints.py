"""How a joint of the arm maps to its servo: id, direction, zero, gear ratio and limits.

``joint_rad = direction * (ticks - zero_ticks) * 2π / (4096 * gear_ratio)``: the servo turns
``gear_ratio`` times for one turn of the joint, ``zero_ticks`` is the servo reading with
the joint at zero and ``direction`` is -1 when they turn opposite ways.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bookbot_bt.drivers.dynamixel.control_table import TICKS_PER_TURN, VELOCITY_UNIT_RPM
from bookbot_bt.drivers.params import Params

RAD_PER_TICK = 2.0 * math.pi / TICKS_PER_TURN
#: rad/s of the servo shaft per unit of present/profile velocity (0.229 rpm).
RADPS_PER_VELOCITY_UNIT = VELOCITY_UNIT_RPM * 2.0 * math.pi / 60.0
#: Largest profile velocity the X-series accepts (the velocity limit's range).
MAX_PROFILE_VELOCITY = 1023


@dataclass(frozen=True)
class JointSpec:
    """One joint: its servo and the mapping between joint radians and servo ticks."""

    name: str
    servo_id: int
    min_rad: float
    max_rad: float
    max_velocity_radps: float = 1.0
    direction: int = 1
    zero_ticks: int = 2048
    gear_ratio: float = 1.0

    def to_ticks(self, position_rad: float) -> int:
        """The goal position in servo ticks for a joint angle in rad."""
        turns = self.direction * position_rad * self.gear_ratio / RAD_PER_TICK
        return self.zero_ticks + round(turns)

    def to_rad(self, ticks: int) -> float:
        """The joint angle in rad for a servo position in ticks."""
        return self.direction * (ticks - self.zero_ticks) * RAD_PER_TICK / self.gear_ratio

    def velocity_radps(self, raw: int) -> float:
        """The joint velocity in rad/s for a present velocity in 0.229 rpm units."""
        return self.direction * raw * RADPS_PER_VELOCITY_UNIT / self.gear_ratio

    def profile_velocity(self, speed_radps: float) -> int:
        """The profile velocity (0.229 rpm units, at least 1) for a joint speed in rad/s."""
        raw = math.ceil(abs(speed_radps) * self.gear_ratio / RADPS_PER_VELOCITY_UNIT)
        return max(1, min(MAX_PROFILE_VELOCITY, raw))

    def within(self, position_rad: float, margin_rad: float = 1e-9) -> bool:
        """Whether ``position_rad`` lies inside the joint limits."""
        return self.min_rad - margin_rad <= position_rad <= self.max_rad + margin_rad


JOINT_KEYS = (
    "id",
    "direction",
    "zero_ticks",
    "gear_ratio",
    "min_rad",
    "max_rad",
    "max_velocity_radps",
)


def joint_from_params(name: str, params: Params, *, default_velocity_radps: float) -> JointSpec:
    """One joint from its section ``devices.arm.joints.NAME``."""
    params.reject_unknown(JOINT_KEYS)
    spec = JointSpec(
        name=name,
        servo_id=params.integer("id", min_value=0, max_value=252),
        direction=params.direction("direction"),
        zero_ticks=params.integer("zero_ticks", 2048),
        gear_ratio=params.number("gear_ratio", 1.0, positive=True),
        min_rad=params.number("min_rad", -math.pi),
        max_rad=params.number("max_rad", math.pi),
        max_velocity_radps=params.number(
            "max_velocity_radps", default_velocity_radps, positive=True
        ),
    )
    if spec.min_rad >= spec.max_rad:
        raise params.error("max_rad", f"must be > min_rad ({spec.min_rad})")
    for key, bound in (("min_rad", spec.min_rad), ("max_rad", spec.max_rad)):
        ticks = spec.to_ticks(bound)
        if not 0 <= ticks < TICKS_PER_TURN:
            raise params.error(
                key, f"{bound} rad is servo position {ticks}, outside 0..4095 (one turn)"
            )
    return spec


def joints_from_params(params: Params, *, default_velocity_radps: float) -> tuple[JointSpec, ...]:
    """Every joint of ``devices.arm.joints``, in file order, with distinct servo ids."""
    section = params.section("joints")
    if not section.names():
        raise params.error("joints", "no joints")
    specs: list[JointSpec] = []
    seen: dict[int, str] = {}
    for name in section.names():
        spec = joint_from_params(
            name, section.section(name), default_velocity_radps=default_velocity_radps
        )
        if spec.servo_id in seen:
            raise section.section(name).error(
                "id", f"id {spec.servo_id} is also {seen[spec.servo_id]}"
            )
        seen[spec.servo_id] = name
        specs.append(spec)
    return tuple(specs)
