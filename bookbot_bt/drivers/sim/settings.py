"""The simulation's settings: the ``sim`` section of the robot config, checked.

Every key is optional; an unknown key or a wrong value is a ConfigError naming
``sim.KEY``. Lengths the user writes are in millimetres or metres as the key says, angles
in degrees; the settings hold metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bookbot_bt.errors import ConfigError

#: key: (default, low, high) for the numeric settings, in the units of the key's name.
NUMBERS: dict[str, tuple[float, float, float]] = {
    "step_ms": (5.0, 0.5, 50.0),
    "max_speed_mps": (0.3, 0.05, 1.0),
    "turn_rate_dps": (60.0, 5.0, 360.0),
    "accel_mps2": (0.5, 0.05, 5.0),
    "turn_accel_dps2": (115.0, 5.0, 3600.0),
    "odometry_scale_error": (0.005, 0.0, 0.1),
    "odometry_yaw_drift_dpm": (0.3, 0.0, 10.0),
    "localisation_noise_mm": (2.0, 0.0, 50.0),
    "waver_mm": (1.5, 0.0, 20.0),
    "waver_period_s": (3.0, 0.2, 60.0),
    "gripper_speed_mps": (0.05, 0.005, 1.0),
    "wedge_mm": (2.0, 0.0, 10.0),
    "tilt_mm": (6.0, 0.0, 30.0),
    "friction": (0.6, 0.05, 2.0),
    "min_patch_mm2": (150.0, 0.0, 5000.0),
    "fill": (0.8, 0.1, 1.0),
    "gap_max_mm": (40.0, 0.0, 200.0),
    "touching_fraction": (0.4, 0.0, 1.0),
    "lean_fraction": (0.15, 0.0, 1.0),
    "lean_max_deg": (25.0, 0.0, 30.0),
    "spine_spread_mm": (10.0, 0.0, 40.0),
    "image_noise": (2.0, 0.0, 50.0),
    "waver_rot_deg": (0.0, 0.0, 5.0),
    "fill_min": (0.0, 0.0, 1.0),
    "thickness_min_mm": (12.0, 4.0, 100.0),
    "thickness_max_mm": (50.0, 4.0, 100.0),
    "camera_offset_mm": (0.0, 0.0, 20.0),
    "camera_rot_deg": (0.0, 0.0, 5.0),
    "joint_offset_deg": (0.0, 0.0, 5.0),
    "shelf_offset_mm": (0.0, 0.0, 50.0),
    "latency_ms": (0.0, 0.0, 500.0),
    "arm_accel_rps2": (4.0, 0.1, 100.0),
    "neighbour_press_n": (1.0, 0.0, 50.0),
    "paper_friction": (0.35, 0.0, 2.0),
    "board_friction": (0.4, 0.0, 2.0),
    "push_force_n": (10.0, 0.5, 100.0),
    "load_noise": (0.03, 0.0, 1.0),
    "load_delay_ms": (40.0, 0.0, 1000.0),
    "overload_s": (0.5, 0.0, 10.0),
}
OTHER_KEYS = ("seed", "start", "books", "world", "render_variation", "fault")
WORLDS = ("geometric", "physics")
FAULT_KINDS = ("stack", "neighbour", "drop")


@dataclass(frozen=True)
class SimSettings:
    """Checked simulation settings (SI units inside).

    Attributes:
        seed: the one seed of the world's generation, noise and wavering.
        start: where the base starts: a pose name or shelf id of the map, or (x, y, yaw).
        books: "generate" (from the seed, for boards the map lists no books for) or
            "listed" (only the map's listed books; other boards stay empty).
        step_s: the longest internal integration step.
        max_speed_mps, turn_rate, accel_mps2: the base's limits (turn rate in rad/s).
        turn_accel: the base's angular acceleration limit (rad/s^2; 2 rad/s^2, the rate
            at which it already slowed its turns): its turn rate changes no faster.
        odometry_scale_error, odometry_yaw_drift: wheel odometry errors: relative error of
            the distance, and yaw error per metre driven (rad/m).
        localisation_noise_m: error of the map-based fix the base gets at each waypoint.
        waver_m: amplitude of the slow wavering of the hand (per axis).
        waver_period_s: its mean period.
        gripper_speed_mps: finger opening/closing speed.
        wedge_m: largest overlap of a fingertip with a book's top that still wedges into
            the gap, pushing the book aside (the paper: within 2 mm it inserts smoothly).
        tilt_m: deeper than that but at most this far inside a book's side, the finger
            rides down its top edge and tips it away; deeper still it pushes it back.
        friction: pad-to-cover friction coefficient.
        min_patch_m2: smallest pad contact area, per finger, of a grasp that holds.
        fill: fraction of each board's length the generated books fill, at most.
        gap_max_m, touching_fraction: generated gaps: a fraction touch (0 mm), the others
            are uniform up to gap_max_m.
        lean_fraction, lean_max: generated leaning books and their largest lean (rad).
        spine_spread_m: generated spine faces spread over this range of depth.
        image_noise: standard deviation of the camera's grey-level noise.
        waver_rot: amplitude of the hand's rotational wavering about its wrist (rad/axis).
        fill_min: generated rows fill between ``fill_min`` and ``fill`` of the board
            (0: between 60 % and 100 % of ``fill``, the first stage's rule).
        thickness_min_m, thickness_max_m: range of generated thicknesses.
        world: "geometric" (these rules) or "physics" (MuJoCo, drivers/sim/physics).
        render_variation: the camera draws the perception renderer's randomised
            appearance for each board (seeded), instead of the plain look.
        camera_offset_m, camera_rot: the camera's true mounting differs from the robot
            description by this (a seeded direction; translation m, rotation rad).
        joint_offset: each joint's encoder zero is off by up to this (uniform, rad).
        shelf_offset_m: each shelf stands up to this far from its mapped pose (uniform
            in x and y, and a yaw of offset over half the shelf's length).
        latency_s: a frame shows the world this long before its capture (and is
            stamped so); the load readings lag by ``load_delay_s`` besides.
        arm_accel: the arm joints' acceleration limit (rad/s^2).
        neighbour_press_n: the normal force between two books touching in a row (N).
        paper_friction, board_friction: cover-to-cover and cover-to-board coefficients.
        push_force_n: the most a finger pushes sideways before the arm stalls (N).
        load_noise: standard deviation of the servo load readings (fraction of torque).
        load_delay_s: the load readings' lag.
        overload_s: a joint blocked this long trips the servo's overload error (the
            goal fails); until then it only shows in the load and joint error.
        fault: an injected fault of a benchmark trial: {kind: stack|neighbour|drop,
            book: ID}, or None.
    """

    seed: int = 0
    start: str | tuple[float, float, float] = "home"
    books: str = "generate"
    step_s: float = 0.005
    max_speed_mps: float = 0.3
    turn_rate: float = math.radians(60.0)
    accel_mps2: float = 0.5
    turn_accel: float = 2.0
    odometry_scale_error: float = 0.005
    odometry_yaw_drift: float = math.radians(0.3)
    localisation_noise_m: float = 0.002
    waver_m: float = 0.0015
    waver_period_s: float = 3.0
    gripper_speed_mps: float = 0.05
    wedge_m: float = 0.002
    tilt_m: float = 0.006
    friction: float = 0.6
    min_patch_m2: float = 150e-6
    fill: float = 0.8
    gap_max_m: float = 0.040
    touching_fraction: float = 0.4
    lean_fraction: float = 0.15
    lean_max: float = math.radians(25.0)
    spine_spread_m: float = 0.010
    image_noise: float = 2.0
    waver_rot: float = 0.0
    fill_min: float = 0.0
    thickness_min_m: float = 0.012
    thickness_max_m: float = 0.050
    world: str = "geometric"
    render_variation: bool = False
    camera_offset_m: float = 0.0
    camera_rot: float = 0.0
    joint_offset: float = 0.0
    shelf_offset_m: float = 0.0
    latency_s: float = 0.0
    arm_accel: float = 4.0
    neighbour_press_n: float = 1.0
    paper_friction: float = 0.35
    board_friction: float = 0.4
    push_force_n: float = 10.0
    load_noise: float = 0.03
    load_delay_s: float = 0.04
    overload_s: float = 0.5
    fault: tuple[str, str] | None = None

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], *, source: str = "") -> SimSettings:
        """Check the ``sim`` section of a robot config."""

        def fail(key: str, message: str) -> ConfigError:
            return ConfigError(message, source=source, key=f"sim.{key}")

        for key in data:
            if key not in NUMBERS and key not in OTHER_KEYS:
                raise fail(
                    str(key), f"unknown key (expected one of {', '.join((*OTHER_KEYS, *NUMBERS))})"
                )
        value: dict[str, float] = {}
        for key, (default, low, high) in NUMBERS.items():
            raw = data.get(key, default)
            if isinstance(raw, bool) or not isinstance(raw, (int, float)):
                raise fail(key, f"expected a number, got {raw!r}")
            if not low <= float(raw) <= high:
                raise fail(key, f"must be within {low:g} to {high:g}, got {raw!r}")
            value[key] = float(raw)
        seed = data.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise fail("seed", f"expected a non-negative integer, got {seed!r}")
        books = data.get("books", "generate")
        if books not in ("generate", "listed"):
            raise fail("books", f"expected 'generate' or 'listed', got {books!r}")
        start = _start(data.get("start", "home"), fail)
        world = data.get("world", "geometric")
        if world not in WORLDS:
            raise fail("world", f"expected one of {', '.join(WORLDS)}, got {world!r}")
        variation = data.get("render_variation", False)
        if not isinstance(variation, bool):
            raise fail("render_variation", f"expected true or false, got {variation!r}")
        if value["thickness_min_mm"] > value["thickness_max_mm"]:
            raise fail("thickness_min_mm", "must not exceed thickness_max_mm")
        if value["fill_min"] > value["fill"]:
            raise fail("fill_min", "must not exceed fill")
        return cls(
            seed=seed,
            start=start,
            books=str(books),
            step_s=value["step_ms"] / 1000.0,
            max_speed_mps=value["max_speed_mps"],
            turn_rate=math.radians(value["turn_rate_dps"]),
            accel_mps2=value["accel_mps2"],
            turn_accel=math.radians(value["turn_accel_dps2"]),
            odometry_scale_error=value["odometry_scale_error"],
            odometry_yaw_drift=math.radians(value["odometry_yaw_drift_dpm"]),
            localisation_noise_m=value["localisation_noise_mm"] / 1000.0,
            waver_m=value["waver_mm"] / 1000.0,
            waver_period_s=value["waver_period_s"],
            gripper_speed_mps=value["gripper_speed_mps"],
            wedge_m=value["wedge_mm"] / 1000.0,
            tilt_m=value["tilt_mm"] / 1000.0,
            friction=value["friction"],
            min_patch_m2=value["min_patch_mm2"] * 1e-6,
            fill=value["fill"],
            gap_max_m=value["gap_max_mm"] / 1000.0,
            touching_fraction=value["touching_fraction"],
            lean_fraction=value["lean_fraction"],
            lean_max=math.radians(value["lean_max_deg"]),
            spine_spread_m=value["spine_spread_mm"] / 1000.0,
            image_noise=value["image_noise"],
            waver_rot=math.radians(value["waver_rot_deg"]),
            fill_min=value["fill_min"],
            thickness_min_m=value["thickness_min_mm"] / 1000.0,
            thickness_max_m=value["thickness_max_mm"] / 1000.0,
            world=str(world),
            render_variation=variation,
            camera_offset_m=value["camera_offset_mm"] / 1000.0,
            camera_rot=math.radians(value["camera_rot_deg"]),
            joint_offset=math.radians(value["joint_offset_deg"]),
            shelf_offset_m=value["shelf_offset_mm"] / 1000.0,
            latency_s=value["latency_ms"] / 1000.0,
            arm_accel=value["arm_accel_rps2"],
            neighbour_press_n=value["neighbour_press_n"],
            paper_friction=value["paper_friction"],
            board_friction=value["board_friction"],
            push_force_n=value["push_force_n"],
            load_noise=value["load_noise"],
            load_delay_s=value["load_delay_ms"] / 1000.0,
            overload_s=value["overload_s"],
            fault=_fault(data.get("fault"), fail),
        )


def _fault(raw: Any, fail: Any) -> tuple[str, str] | None:
    if raw is None:
        return None
    if (
        isinstance(raw, Mapping)
        and set(raw) == {"kind", "book"}
        and raw["kind"] in FAULT_KINDS
        and isinstance(raw["book"], str)
    ):
        return (str(raw["kind"]), str(raw["book"]))
    raise fail("fault", f"expected {{kind: {'|'.join(FAULT_KINDS)}, book: ID}}, got {raw!r}")


def _start(raw: Any, fail: Any) -> str | tuple[float, float, float]:
    if isinstance(raw, str) and raw:
        return raw
    if isinstance(raw, Mapping) and set(raw) == {"x_m", "y_m", "yaw_deg"}:
        numbers = [raw["x_m"], raw["y_m"], raw["yaw_deg"]]
        if all(isinstance(n, (int, float)) and not isinstance(n, bool) for n in numbers):
            return (float(numbers[0]), float(numbers[1]), math.radians(float(numbers[2])))
    raise fail("start", "expected a pose name, a shelf id or {x_m, y_m, yaw_deg}")
