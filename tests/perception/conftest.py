"""Shared fixtures: the shipped sensor model and a few rendered shelves."""

from __future__ import annotations

from pathlib import Path

import pytest

from bookbot_bt.perception import SensorModel
from tests.perception.speed_refs import FramePairs, varied_pairs

SENSOR_PATH = Path(__file__).resolve().parents[2] / "bookbot_bt" / "data" / "sensor.yaml"


@pytest.fixture(scope="session")
def sensor() -> SensorModel:
    return SensorModel.from_yaml(SENSOR_PATH)


@pytest.fixture(scope="session")
def varied_frame_pairs(sensor: SensorModel) -> FramePairs:
    """The laser and laser-off frames of speed_refs.SEEDS' shelves, rendered once: the
    speed tests compare each kernel with its numpy form on them."""
    return varied_pairs(sensor)
