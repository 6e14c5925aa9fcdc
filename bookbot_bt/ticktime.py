"""How long the tree's ticks take on the wall clock: the executive's latency budget.

At 20 Hz a tick has 50 ms; anything a skill computes inside one delays every other node,
a stop included. `TickTimer` keeps every tick's duration and, for the slowest ticks, the
node that took most of it: `NodeTimer`, a py_trees visitor, charges the time between two
nodes' yields to the node just yielded (its ``initialise()`` and ``update()``; children
yield before their parent, so a composite is charged only its own work).
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass

import numpy as np
import py_trees

#: How many of the slowest ticks a `TickStats` names.
SLOWEST = 3


@dataclass(frozen=True)
class TickStats:
    """Percentiles of tick durations, in milliseconds (zeros when nothing was ticked)."""

    count: int
    p50_ms: float
    p90_ms: float
    p99_ms: float
    max_ms: float
    mean_ms: float
    slowest: tuple[tuple[float, str], ...] = ()  # (ms, the node that took most of it)

    def as_json(self) -> dict[str, object]:
        figures: dict[str, object] = {
            "count": self.count,
            "p50_ms": round(self.p50_ms, 4),
            "p90_ms": round(self.p90_ms, 4),
            "p99_ms": round(self.p99_ms, 4),
            "max_ms": round(self.max_ms, 4),
            "mean_ms": round(self.mean_ms, 4),
        }
        figures["slowest"] = [{"ms": round(ms, 3), "node": node} for ms, node in self.slowest]
        return figures

    def line(self) -> str:
        return f"tick p50 {self.p50_ms:.2f} ms, p99 {self.p99_ms:.2f} ms, max {self.max_ms:.2f} ms"


class TickTimer:
    """Collects tick durations in seconds, and the heaviest node of the slowest ticks."""

    def __init__(self) -> None:
        self._durations_s: list[float] = []
        self._slowest: list[tuple[float, str]] = []  # a min-heap of the slowest

    def add(self, duration_s: float, heaviest: str = "") -> None:
        self._durations_s.append(duration_s)
        heapq.heappush(self._slowest, (duration_s, heaviest))
        if len(self._slowest) > SLOWEST:
            heapq.heappop(self._slowest)

    def stats(self) -> TickStats:
        if not self._durations_s:
            return TickStats(0, 0.0, 0.0, 0.0, 0.0, 0.0)
        ms = np.asarray(self._durations_s) * 1e3
        p50, p90, p99 = np.percentile(ms, [50, 90, 99])
        slowest = tuple((s * 1e3, node) for s, node in sorted(self._slowest, reverse=True))
        return TickStats(
            len(ms), float(p50), float(p90), float(p99), float(ms.max()), float(ms.mean()), slowest
        )


class NodeTimer(py_trees.visitors.VisitorBase):
    """Which node of a tick took most of its wall time (see the module's docstring)."""

    def __init__(self) -> None:
        super().__init__(full=False)
        self._last_s = 0.0
        self._costs: dict[str, float] = {}
        self.heaviest = ""

    def initialise(self) -> None:
        self._last_s = time.perf_counter()
        self._costs = {}

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        now_s = time.perf_counter()
        self._costs[behaviour.name] = self._costs.get(behaviour.name, 0.0) + now_s - self._last_s
        self._last_s = now_s

    def finalise(self) -> None:
        self.heaviest = max(self._costs, key=self._costs.__getitem__, default="")
