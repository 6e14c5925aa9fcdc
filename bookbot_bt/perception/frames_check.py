"""Checks of the frames handed to perception: type, size, emptiness."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.errors import PerceptionError
from bookbot_bt.perception.sensor import SensorModel


def check_frame(image: Any, sensor: SensorModel, name: str) -> NDArray[np.uint8]:
    """The frame as a contiguous uint8 (height, width) array, or a clear PerceptionError."""
    if not isinstance(image, np.ndarray):
        raise PerceptionError(f"expected a numpy array, got {type(image).__name__}", source=name)
    if image.size == 0:
        raise PerceptionError("the frame is empty", source=name)
    if image.dtype != np.uint8:
        raise PerceptionError(f"expected 8-bit grey (uint8), got {image.dtype}", source=name)
    if image.ndim != 2:
        raise PerceptionError(
            f"expected one grey channel (2-D), got shape {image.shape}", source=name
        )
    if image.shape != (sensor.height, sensor.width):
        raise PerceptionError(
            f"frame is {image.shape[1]} x {image.shape[0]} px but the sensor "
            f"({sensor.source}) expects {sensor.width} x {sensor.height}",
            source=name,
        )
    return np.ascontiguousarray(image)
