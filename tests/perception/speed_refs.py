"""Shared inputs and small reference forms of the speed equivalence tests
(``test_speed_*.py``): the rendered shelves, anchors anywhere on the image and past it,
clamped gathers, the per-row median of the finite values, and the numpy forms of two
kernels' steps (the ghosts' clipped run widths, the saturated run's leading rows)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.evaluate import varied_frames
from bookbot_bt.perception.order_stats import clamp
from bookbot_bt.perception.render import FACTORS
from bookbot_bt.perception.saturated import FULL_SCALE, SAT_RUN

FloatArray = NDArray[np.float64]
#: Laser and laser-off frames, shelf by shelf.
FramePairs = list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]
#: Shelves no benchmark uses: one nominal, two with every variation factor.
SEEDS = [[77, 3, 0], [77, 3, 1], [77, 3, 2]]


def varied_pairs(sensor: SensorModel) -> FramePairs:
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


def run_widths(
    laser: NDArray[np.uint8], cols: NDArray[np.intp]
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """The runs of at least SAT_RUN saturated rows in the columns ``cols`` of ``laser``:
    (index into ``cols``, first row, last row, width in rows), ordered by column then row.
    The width is the run's length plus, at each end, the share of the way from the lower
    neighbour's level to full scale the neighbour reaches."""
    height = laser.shape[0]
    sat = laser[:, cols] >= FULL_SCALE  # (rows, columns)
    padded = np.zeros((len(cols), height + 2), np.int8)
    padded[:, 1:-1] = sat.T
    step = np.diff(padded, axis=1)
    k_start, first = np.nonzero(step == 1)
    _, stop = np.nonzero(step == -1)  # the same order: one end per start
    last = stop - 1
    long = last - first + 1 >= SAT_RUN
    k, first, last = k_start[long], first[long], last[long]
    c = cols[k]
    above = laser[clamp(first - 1, 0, height - 1), c].astype(np.float64)
    below = laser[clamp(last + 1, 0, height - 1), c].astype(np.float64)
    floor = np.minimum(above, below)
    span = np.maximum(FULL_SCALE - floor, 1.0)
    width = (last - first + 1) + clamp((above - floor) / span, 0.0, 1.0)
    width = width + clamp((below - floor) / span, 0.0, 1.0)
    return k, first, last, width


def leading(values: NDArray[np.bool_]) -> NDArray[np.intp]:
    """Per column of ``values``, how many of its first rows are all True (what
    ``np.cumprod(values, axis=0).sum(axis=0)`` counts, at a fraction of its cost)."""
    out: NDArray[np.intp] = np.where(values.all(axis=0), len(values), np.argmin(values, axis=0))
    return out
