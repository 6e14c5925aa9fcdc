"""The executive's one clock (ARCHITECTURE.md, Time).

Under the simulation the runner steps a `SimClock`; on hardware a `WallClock` reads the
monotonic wall clock. Skills, decorators, `wait` and the simulated devices read time only
through a `Clock`, never through `time.monotonic()` directly.
"""

from __future__ import annotations

import time
from typing import Protocol, runtime_checkable


@runtime_checkable
class Clock(Protocol):
    """A source of time in seconds since the run started."""

    def now(self) -> float:
        """Seconds since the clock started."""
        ...


class SimClock:
    """Simulated time, advanced explicitly by whoever steps the simulation."""

    def __init__(self, start_s: float = 0.0) -> None:
        self._now = start_s

    def now(self) -> float:
        return self._now

    def advance(self, dt_s: float) -> float:
        """Move time forward by ``dt_s`` seconds and return the new time."""
        if dt_s < 0:
            raise ValueError(f"time cannot go backwards (dt_s={dt_s})")
        self._now += dt_s
        return self._now

    def advance_to(self, t_s: float) -> float:
        """Set time to ``t_s`` (not earlier than now); steppers use it to avoid drift."""
        if t_s < self._now:
            raise ValueError(f"time cannot go backwards ({t_s} < {self._now})")
        self._now = t_s
        return self._now


class WallClock:
    """The monotonic wall clock, zeroed when constructed."""

    def __init__(self) -> None:
        self._start = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._start
