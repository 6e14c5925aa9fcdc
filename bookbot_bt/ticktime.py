"""How long the tree's ticks take on the wall clock: the executive's latency budget.

At 20 Hz a tick has 50 ms; anything a skill computes inside one delays every other node,
a stop included. `TickTimer` keeps every tick's duration; `TickStats` gives percentiles.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class TickStats:
    """Percentiles of tick durations, in milliseconds (zeros when nothing was ticked)."""

    count: int
    p50_ms: float
    p90_ms: float
    p99_ms: float
    max_ms: float
    mean_ms: float

    def as_json(self) -> dict[str, float | int]:
        return {key: round(value, 4) for key, value in asdict(self).items()}

    def line(self) -> str:
        return f"tick p50 {self.p50_ms:.2f} ms, p99 {self.p99_ms:.2f} ms, max {self.max_ms:.2f} ms"


class TickTimer:
    """Collects tick durations in seconds."""

    def __init__(self) -> None:
        self._durations_s: list[float] = []

    def add(self, duration_s: float) -> None:
        self._durations_s.append(duration_s)

    def stats(self) -> TickStats:
        if not self._durations_s:
            return TickStats(0, 0.0, 0.0, 0.0, 0.0, 0.0)
        ms = np.asarray(self._durations_s) * 1e3
        p50, p90, p99 = np.percentile(ms, [50, 90, 99])
        return TickStats(
            len(ms), float(p50), float(p90), float(p99), float(ms.max()), float(ms.mean())
        )
