"""The factory: sim:// delegation, no mixing of sim:// and real devices."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.config import parse_config
from bookbot_bt.drivers.factory import build_drivers
from bookbot_bt.drivers.interfaces import DriverSet
from bookbot_bt.errors import ConfigError

ALL_SIM = {name: {"url": "sim://"} for name in ("base", "arm", "gripper", "camera", "laser")}


def test_mixing_sim_and_real_devices_names_the_key() -> None:
    devices = {**ALL_SIM, "laser": {"url": "loop://"}}
    config = parse_config({"devices": devices}, source="robot.yaml", base_dir=Path("."))
    with pytest.raises(ConfigError) as caught:
        build_drivers(config, SimClock())
    assert caught.value.key == "devices.laser.url"
    assert caught.value.source == "robot.yaml"


def test_all_sim_delegates_to_the_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    config = parse_config({"devices": ALL_SIM}, source="robot.yaml", base_dir=Path("."))
    clock = SimClock()
    seen: list[object] = []
    sentinel = object.__new__(DriverSet)

    def fake_build(cfg: object, clk: object) -> DriverSet:
        seen.extend([cfg, clk])
        return sentinel

    fake = types.ModuleType("bookbot_bt.drivers.sim")
    fake.build_sim_drivers = fake_build  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "bookbot_bt.drivers.sim", fake)
    assert build_drivers(config, clock) is sentinel
    assert seen == [config, clock]


def test_the_shipped_config_builds_the_simulation() -> None:
    from bookbot_bt.config import load_config

    drivers = build_drivers(load_config(None), SimClock())
    try:
        assert drivers.simulated
        assert len(drivers.arm.joint_positions()) == len(drivers.arm.joint_names)
    finally:
        drivers.close_all()


def test_a_non_serial_url_for_the_arm_names_the_key() -> None:
    devices: dict[str, dict[str, object]] = {
        name: {"url": "loop://"} for name in ("base", "arm", "gripper", "camera", "laser")
    }
    devices["arm"] = {"url": "camera://0", "joints": {"j1": {"id": 1}}}
    config = parse_config({"devices": devices}, source="robot.yaml", base_dir=Path("."))
    with pytest.raises(ConfigError) as caught:
        build_drivers(config, SimClock())
    assert caught.value.key == "devices.arm.url"
