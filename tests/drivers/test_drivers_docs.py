"""docs/drivers.md and the example configs cannot drift from the drivers' parameters."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from bookbot_bt.drivers.arm import ARM_KEYS
from bookbot_bt.drivers.camera import CAMERA_KEYS
from bookbot_bt.drivers.gripper import GRIPPER_KEYS
from bookbot_bt.drivers.joints import JOINT_KEYS
from bookbot_bt.drivers.laser import LASER_KEYS
from bookbot_bt.drivers.odrive.base_settings import BASE_KEYS

DOCS = Path(__file__).resolve().parents[2] / "docs"
KEYS = {
    "arm": ARM_KEYS,
    "gripper": GRIPPER_KEYS,
    "base": BASE_KEYS,
    "laser": LASER_KEYS,
    "camera": CAMERA_KEYS,
}


@pytest.mark.parametrize("device", sorted(KEYS))
def test_every_parameter_is_documented(device: str) -> None:
    text = (DOCS / "drivers.md").read_text()
    section = text.split(f"`devices.{device}`", 1)[1]
    missing = [key for key in KEYS[device] if f"`{key}`" not in text and key not in section]
    assert missing == []


def test_joint_keys_are_documented() -> None:
    text = (DOCS / "drivers.md").read_text()
    assert [key for key in JOINT_KEYS if f"NAME.{key}" not in text and f"`{key}`" not in text] == []


@pytest.mark.parametrize("name", ["robot-hardware.example.yaml", "robot-emulator.yaml"])
def test_example_configs_use_only_known_keys(name: str) -> None:
    devices = yaml.safe_load((DOCS / name).read_text())["devices"]
    for device, section in devices.items():
        unknown = set(section) - set(KEYS[device]) - {"url"}
        assert unknown == set(), f"{name}: devices.{device}"
    for joint, spec in devices["arm"]["joints"].items():
        assert set(spec) <= set(JOINT_KEYS), joint
