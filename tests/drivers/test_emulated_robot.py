"""The whole robot from docs/robot-emulator.yaml: every driver on its emulator."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from bookbot_bt.clock import WallClock
from bookbot_bt.config import load_config
from bookbot_bt.drivers.arm import DynamixelArm
from bookbot_bt.drivers.emulators.registry import is_registered
from bookbot_bt.drivers.factory import build_drivers
from bookbot_bt.drivers.interfaces import DriverSet

EMULATOR_CONFIG = Path(__file__).resolve().parents[2] / "docs" / "robot-emulator.yaml"


@pytest.fixture
def robot() -> Iterator[DriverSet]:
    drivers = build_drivers(load_config(EMULATOR_CONFIG), WallClock())
    yield drivers
    assert drivers.close_all() == []


def test_every_device_is_built_on_its_emulator(robot: DriverSet) -> None:
    assert isinstance(robot.arm, DynamixelArm)
    assert robot.arm.joint_names == ("j1", "j2", "j3", "j4", "j5", "j6")
    assert robot.arm.bus is robot.gripper.bus  # type: ignore[attr-defined]
    assert is_registered("dynamixel") and is_registered("odrive")
    assert np.allclose(robot.arm.joint_positions(), 0.0, atol=1e-3)
    assert 0.0 < robot.gripper.width() < 0.07
    assert robot.base.odometry().x == 0.0


def test_the_laser_stripe_shows_in_the_camera_frames(robot: DriverSet) -> None:
    dark = robot.camera.capture()
    robot.laser.set(True)
    lit = robot.camera.capture()
    assert not dark.laser_on and lit.laser_on
    assert lit.image.max() > 200 >= dark.image.max()
    assert robot.laser.port.rts  # type: ignore[attr-defined]
    robot.laser.stop()
    assert not robot.laser.is_on()


def test_closing_stops_the_emulators_it_started() -> None:
    drivers = build_drivers(load_config(EMULATOR_CONFIG), WallClock())
    assert drivers.close_all() == []
    assert not is_registered("dynamixel") and not is_registered("odrive")
