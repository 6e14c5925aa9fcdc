"""Lockstep: the simulated world waits, between ticks, for the computer to finish thinking.

Under the simulated clock the runner steps time as fast as the machine allows, so what a
skill computes off the tick (perception, planning: `bookbot_bt.skills.support.work`) or
what a simulated device produces in its own thread (the sim camera's frames) would
otherwise arrive after a number of ticks that depends on how fast this machine is, and a
run would not repeat for a seed. So each such piece of work is *held* on the clock with
the clock time it is due (a job: when its declared charge runs out; a sim frame: the
instant it was exposed). Before each tick, `settle` waits for every held piece whose due
time has come: the clock does not move while it waits, and the tick itself only polls.
On a wall clock nothing is held and nothing waits: work arrives when it arrives.

```python
hold(clock, due_s, future)      # done by the skill helpers when they submit work
waited_s = settle(clock)        # done by `bookbot_bt.api.Executive.tick` before the tree
```
"""

from __future__ import annotations

import logging
import threading
import time
import weakref
from concurrent.futures import Future, wait
from typing import Any

from bookbot_bt.clock import SimClock

#: Due times within this of the clock's present time count as due (float round-off).
EPSILON_S = 1e-9

#: The longest `settle` waits (wall s) before it warns and lets the world go on: work hung
#: for that long must not hang the run (its skill keeps polling; a halt cancels it).
SETTLE_LIMIT_S = 60.0

LOGGER = logging.getLogger("bookbot.lockstep")


class Ledger:
    """The work held on one simulated clock: (due time, future) pairs."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._held: list[tuple[float, Future[Any]]] = []
        self.waited_s = 0.0  # wall time spent waiting in `settle` so far

    def hold(self, due_s: float, future: Future[Any]) -> None:
        with self._lock:
            self._held.append((float(due_s), future))

    def release(self, future: Future[Any]) -> None:
        """Stop holding ``future`` (its work was cancelled: nobody waits for it)."""
        with self._lock:
            self._held = [(due, held) for due, held in self._held if held is not future]

    def pending(self) -> int:
        with self._lock:
            return sum(1 for _, future in self._held if not future.done())

    def settle(self, now_s: float) -> float:
        """Wait for every held future due by ``now_s``; returns the wall time waited (s)."""
        with self._lock:
            self._held = [(due, f) for due, f in self._held if not f.done()]
            due = [f for when, f in self._held if when <= now_s + EPSILON_S]
        if not due:
            return 0.0
        start = time.perf_counter()
        # Done, failed or cancelled alike: the work's error is its waiter's business.
        _, late = wait(due, timeout=SETTLE_LIMIT_S)
        if late:
            LOGGER.warning(
                "%d piece(s) of work still running after %g s; the simulated world goes on "
                "without them (this run may not repeat for its seed)",
                len(late),
                SETTLE_LIMIT_S,
            )
            with self._lock:
                self._held = [(when, f) for when, f in self._held if f not in late]
        waited = time.perf_counter() - start
        with self._lock:
            self.waited_s += waited
        return waited


_ledgers: weakref.WeakKeyDictionary[SimClock, Ledger] = weakref.WeakKeyDictionary()
_ledgers_lock = threading.Lock()


def ledger(clock: Any) -> Ledger | None:
    """The ledger of a simulated clock (None for any other clock: nothing is held)."""
    if not isinstance(clock, SimClock):
        return None
    with _ledgers_lock:
        found = _ledgers.get(clock)
        if found is None:
            found = _ledgers[clock] = Ledger()
        return found


def hold(clock: Any, due_s: float | None, future: Future[Any]) -> None:
    """Hold ``future`` on ``clock`` until ``due_s`` (no-op on a wall clock or without a due
    time)."""
    book = ledger(clock)
    if book is not None and due_s is not None:
        book.hold(due_s, future)


def release(clock: Any, future: Future[Any]) -> None:
    """Stop holding ``future`` on ``clock`` (its work was cancelled)."""
    book = ledger(clock)
    if book is not None:
        book.release(future)


def settle(clock: Any) -> float:
    """Wait for the work held on ``clock`` that is due by its present time; returns the wall
    time waited (0 on a wall clock)."""
    book = ledger(clock)
    return book.settle(float(clock.now())) if book is not None else 0.0
