"""Servo ids: distinct across every device on one bus, within 0..252, checked before any
port opens, by `run` and `devices check` alike (exit 2 naming both owners)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from bookbot_bt.cli import main
from bookbot_bt.config import load_config
from bookbot_bt.drivers.emulators.registry import is_registered
from bookbot_bt.drivers.validate import validate_devices
from bookbot_bt.errors import ConfigError

EMULATOR_CONFIG = Path(__file__).resolve().parents[2] / "docs" / "robot-emulator.yaml"
TREE = "tree: home\nroot: {go_home: {pose: home}}\n"


def config_file(tmp_path: Path, change: Any) -> Path:
    """docs/robot-emulator.yaml with ``change(data)`` applied, written to tmp_path."""
    data = yaml.safe_load(EMULATOR_CONFIG.read_text())
    change(data)
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def gripper_on_j1(data: dict[str, Any]) -> None:
    data["devices"]["gripper"]["id"] = 1


def run_and_check(tmp_path: Path, config: Path, capsys: pytest.CaptureFixture[str]) -> list[str]:
    """The stderr of `bookbot run` and of `bookbot devices check`, each asserted to exit 2."""
    tree = tmp_path / "home.yaml"
    tree.write_text(TREE)
    errors = []
    for argv in (
        ["run", str(tree), "--config", str(config)],
        ["devices", "check", "--config", str(config)],
    ):
        assert main(argv) == 2, argv
        captured = capsys.readouterr()
        errors.append(captured.err)
    return errors


def test_a_gripper_id_equal_to_a_joint_id_is_refused_naming_both(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = config_file(tmp_path, gripper_on_j1)
    for err in run_and_check(tmp_path, config, capsys):
        assert "devices.gripper.id" in err and "devices.arm.joints.j1.id" in err
        assert str(config) in err and "Traceback" not in err
    assert not is_registered("dynamixel")  # nothing was opened, no servo was switched


@pytest.mark.parametrize("bad", [253, 254, -1, 1000])
def test_ids_outside_the_bus_range_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], bad: int
) -> None:
    def joint(data: dict[str, Any]) -> None:
        data["devices"]["arm"]["joints"]["j3"]["id"] = bad

    def gripper(data: dict[str, Any]) -> None:
        data["devices"]["gripper"]["id"] = bad

    for change, key in ((joint, "devices.arm.joints.j3.id"), (gripper, "devices.gripper.id")):
        for err in run_and_check(tmp_path, config_file(tmp_path, change), capsys):
            assert key in err, err


def test_the_same_id_on_another_bus_is_fine(tmp_path: Path) -> None:
    def apart(data: dict[str, Any]) -> None:
        data["devices"]["gripper"]["url"] = "emulator://hand"
        data["devices"]["gripper"]["id"] = 1

    validate_devices(load_config(config_file(tmp_path, apart)))


def test_url_options_do_not_make_another_bus(tmp_path: Path) -> None:
    def same_port(data: dict[str, Any]) -> None:
        data["devices"]["arm"]["url"] = "serial:///dev/ttyUSB0"
        data["devices"]["gripper"]["url"] = "serial:///dev/ttyUSB0?baud=1000000"
        data["devices"]["gripper"]["id"] = 6

    with pytest.raises(ConfigError, match=r"id 6 is also devices\.arm\.joints\.j6\.id"):
        validate_devices(load_config(config_file(tmp_path, same_port)))


def test_the_base_cannot_share_the_servo_port(tmp_path: Path) -> None:
    def shared(data: dict[str, Any]) -> None:
        data["devices"]["base"]["url"] = data["devices"]["arm"]["url"]

    with pytest.raises(ConfigError, match=r"devices\.base\.url.*one protocol"):
        validate_devices(load_config(config_file(tmp_path, shared)))
