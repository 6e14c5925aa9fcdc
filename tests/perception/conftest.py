"""Shared fixtures: the shipped sensor model and a few rendered shelves."""

from __future__ import annotations

from pathlib import Path

import pytest

from bookbot_bt.perception import SensorModel

SENSOR_PATH = Path(__file__).resolve().parents[2] / "bookbot_bt" / "data" / "sensor.yaml"


@pytest.fixture(scope="session")
def sensor() -> SensorModel:
    return SensorModel.from_yaml(SENSOR_PATH)
