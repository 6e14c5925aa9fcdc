"""Shared inputs and small reference forms of the speed equivalence tests
(``test_speed_*.py``): the rendered shelves, anchors anywhere on the image and past it,
clamped gathers and the per-row median of the finite values."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.evaluate import varied_frames
from bookbot_bt.perception.render import FACTORS

FloatArray = NDArray[np.float64]
#: Shelves no benchmark uses: one nominal, two with every variation factor.
SEEDS = [[77, 3, 0], [77, 3, 1], [77, 3, 2]]


def varied_pairs(sensor: SensorModel) -> list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]:
    """The laser and laser-off frames of the SEEDS shelves."""
    out = []
    for i, seed in enumerate(SEEDS):
        laser, plain, _, _ = varied_frames(seed, tuple(FACTORS) if i else (), sensor)
        out.append((laser, plain))
    return out


def anchors(rng: np.random.Generator, width: int, height: int) -> tuple[FloatArray, FloatArray]:
    """Anchors anywhere on the image, at its border and past it."""
    cols = np.concatenate(
        [rng.uniform(60, width - 60, 20), [0.3, 5.0, 30.0, width - 20.2, width - 1.0, -6.0]]
    )
    rows = np.concatenate(
        [rng.uniform(60, height - 60, 20), [200.0, 10.4, 230.0, 436.0, 100.0, 220.0]]
    )
    return cols, rows


def gather_int(grad: NDArray[np.float32], r: Any, c: Any) -> Any:
    """Samples at integer pixels, clamped to the image."""
    h, w = grad.shape
    return grad.ravel()[np.clip(r, 0, h - 1) * w + np.clip(c, 0, w - 1)]


def row_median(values: FloatArray) -> FloatArray:
    """Per row, the median of the finite values (NaN where none)."""
    finite = np.isfinite(values)
    count = finite.sum(axis=1)
    ordered = np.sort(np.where(finite, values, np.inf), axis=1)
    lo = np.take_along_axis(ordered, np.maximum((count - 1) // 2, 0)[:, None], axis=1)[:, 0]
    hi = np.take_along_axis(ordered, np.maximum(count // 2, 0)[:, None], axis=1)[:, 0]
    out: FloatArray = np.where(count > 0, 0.5 * (lo + hi), np.nan)
    return out
