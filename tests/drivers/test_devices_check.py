"""`bookbot devices check` against the emulators, healthy and with faults."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from bookbot_bt.cli import main
from bookbot_bt.clock import WallClock
from bookbot_bt.config import load_config
from bookbot_bt.drivers.check import check_devices
from bookbot_bt.drivers.emulators.registry import is_registered, start_odrive, start_servo_bus
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator

EMULATOR_CONFIG = Path(__file__).resolve().parents[2] / "docs" / "robot-emulator.yaml"


@pytest.fixture
def servos() -> Iterator[ServoBusEmulator]:
    emulator = start_servo_bus("dynamixel", [1, 2, 3, 4, 5, 7], clock=WallClock())  # no 6
    yield emulator
    emulator.stop()


def test_healthy_emulated_robot_prints_every_device(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["devices", "check", "--config", str(EMULATOR_CONFIG)]) == 0
    out = capsys.readouterr().out
    header, *lines = out.strip().splitlines()
    assert header.split() == ["device", "name", "id", "model", "firmware", "position", "errors"]
    assert len(lines) == 11
    assert "XM430-W350 (1020)" in lines[0] and "2048 ticks" in lines[0]
    assert "ODrive v3.6" in out and "0.5.6" in out
    assert not is_registered("dynamixel")  # the check stopped what it started


def test_overload_and_a_missing_servo_are_reported(
    servos: ServoBusEmulator, capsys: pytest.CaptureFixture[str]
) -> None:
    servos.overload(3)
    status = main(["devices", "check", "--config", str(EMULATOR_CONFIG), "--json"])
    rows = {(row["device"], row["name"]): row for row in json.loads(capsys.readouterr().out)}
    assert status == 1
    assert rows[("arm", "j3")]["errors"] == "overload"
    assert "no reply from id 6" in rows[("arm", "j6")]["errors"]
    assert rows[("arm", "j1")]["errors"] == "none"


def test_odrive_axis_error_is_reported() -> None:
    odrive = start_odrive("odrive", clock=WallClock())
    try:
        odrive.inject_error(0, 0x40)
        rows = check_devices(load_config(EMULATOR_CONFIG))
    finally:
        odrive.stop()
    left = next(row for row in rows if row.name == "left")
    assert left.errors == "motor failed" and not left.ok


def test_bad_config_exits_2_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = EMULATOR_CONFIG.read_text().replace("id: 7", "id: seven")
    config = tmp_path / "robot.yaml"
    config.write_text(text)
    assert main(["devices", "check", "--config", str(config)]) == 2
    assert "devices.gripper.id" in capsys.readouterr().err
