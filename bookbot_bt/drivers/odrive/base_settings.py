"""The ``devices.base`` section of robot.yaml, checked (docs/drivers.md, Base)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.line_follower import FollowerGains
from bookbot_bt.drivers.params import Params

BASE_KEYS = (
    "baudrate",
    "timeout_s",
    "retries",
    "checksum",
    "wheel_radius_m",
    "track_m",
    "left",
    "right",
    "max_speed_mps",
    "max_turn_radps",
    "decel_mps2",
    "watchdog_timeout_s",
    "initial_pose",
    "yaw_tolerance_rad",
    "timeout_margin_s",
    "poll_period_s",
)


@dataclass(frozen=True)
class Wheel:
    """One wheel: its ODrive axis and +1 or -1 so that positive turns drive forward."""

    axis: int
    direction: int


@dataclass(frozen=True)
class PortSettings:
    """How to talk to the ODrive."""

    baudrate: int = 115_200
    timeout_s: float = 0.05
    retries: int = 2
    checksum: bool = True


@dataclass(frozen=True)
class BaseSettings:
    """Everything `ODriveBase.from_params` needs besides the URL and the clock."""

    wheel_radius_m: float
    track_m: float
    left: Wheel
    right: Wheel
    initial_pose: Pose2D
    max_speed_mps: float
    gains: FollowerGains
    watchdog_timeout_s: float
    timeout_margin_s: float
    poll_period_s: float
    port: PortSettings


def read_base_settings(params: Mapping[str, Any], *, source: str = "") -> BaseSettings:
    """Check ``devices.base``; `ConfigError` names the first bad key."""
    p = Params(params, prefix="devices.base", source=source)
    p.reject_unknown(BASE_KEYS)
    wheels = []
    for side, axis, direction in (("left", 0, 1), ("right", 1, -1)):
        section = p.section(side, required=False)
        section.reject_unknown(("axis", "direction"))
        wheels.append(
            Wheel(
                section.integer("axis", axis, min_value=0, max_value=1),
                section.direction("direction", direction),
            )
        )
    if wheels[0].axis == wheels[1].axis:
        raise p.section("right", required=False).error("axis", "same axis as the left wheel")
    pose = p.section("initial_pose", required=False)
    pose.reject_unknown(("x", "y", "yaw"))
    return BaseSettings(
        wheel_radius_m=p.number("wheel_radius_m", positive=True),
        track_m=p.number("track_m", positive=True),
        left=wheels[0],
        right=wheels[1],
        initial_pose=Pose2D(pose.number("x", 0.0), pose.number("y", 0.0), pose.number("yaw", 0.0)),
        max_speed_mps=p.number("max_speed_mps", 0.3, positive=True),
        gains=FollowerGains(
            max_turn_radps=p.number("max_turn_radps", 1.0, positive=True),
            decel_mps2=p.number("decel_mps2", 0.3, positive=True),
            yaw_tolerance_rad=p.number("yaw_tolerance_rad", 0.02, positive=True),
        ),
        watchdog_timeout_s=p.number("watchdog_timeout_s", 0.5, min_value=0.0),
        timeout_margin_s=p.number("timeout_margin_s", 5.0, positive=True),
        poll_period_s=p.number("poll_period_s", 0.02, min_value=0.0),
        port=PortSettings(
            baudrate=p.integer("baudrate", 115_200, min_value=9600),
            timeout_s=p.number("timeout_s", 0.05, positive=True),
            retries=p.integer("retries", 2, min_value=0, max_value=10),
            checksum=p.boolean("checksum", True),
        ),
    )
