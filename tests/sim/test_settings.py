"""The ``sim`` section of the robot config: defaults, units and errors that name the key."""

from __future__ import annotations

import math

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.config import load_config
from bookbot_bt.drivers.sim import SimSettings, SimWorld, build_sim_drivers
from bookbot_bt.errors import ConfigError


def test_defaults_are_in_si_units() -> None:
    settings = SimSettings.from_mapping({})
    assert settings.seed == 0
    assert settings.max_speed_mps == pytest.approx(0.3)
    assert settings.waver_m == pytest.approx(0.0015)
    assert settings.wedge_m == pytest.approx(0.002)
    assert settings.lean_max == pytest.approx(math.radians(25.0))


def test_start_pose_in_degrees_becomes_radians() -> None:
    settings = SimSettings.from_mapping({"start": {"x_m": 1.0, "y_m": 2.0, "yaw_deg": 90}})
    assert settings.start == pytest.approx((1.0, 2.0, math.pi / 2))


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ({"colour": 1}, "sim.colour"),
        ({"seed": -1}, "sim.seed"),
        ({"seed": 1.5}, "sim.seed"),
        ({"waver_mm": "big"}, "sim.waver_mm"),
        ({"max_speed_mps": 3.0}, "sim.max_speed_mps"),
        ({"books": "some"}, "sim.books"),
        ({"start": {"x_m": 1}}, "sim.start"),
    ],
)
def test_bad_settings_name_the_key(section: dict[str, object], key: str) -> None:
    with pytest.raises(ConfigError) as caught:
        SimSettings.from_mapping(section, source="robot.yaml")
    assert caught.value.key == key


def test_build_sim_drivers_checks_the_config_section() -> None:
    config = load_config().with_sim(waver_mm=-1.0)
    with pytest.raises(ConfigError, match=r"sim\.waver_mm"):
        build_sim_drivers(config, SimClock())


def test_build_sim_drivers_gives_a_simulated_driver_set() -> None:
    clock = SimClock(2.0)
    drivers = build_sim_drivers(load_config().with_sim(seed=4), clock)
    assert drivers.simulated
    world = drivers.world
    assert isinstance(world, SimWorld)
    assert world.now_s == 2.0
    assert world.settings.seed == 4
    drivers.step(2.5)
    assert world.now_s == pytest.approx(2.5)
    assert drivers.close_all() == []
