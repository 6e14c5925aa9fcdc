"""A small thread that runs a driver's control cycle at a fixed rate (optional streaming).

The first error the cycle raises stops the thread and is kept; the driver re-raises it at
its next poll (`raise_error`), so a lost port is reported where the skill is looking.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable


class Streamer:
    """Call ``cycle`` every ``1 / rate_hz`` seconds of wall time in a daemon thread."""

    def __init__(self, cycle: Callable[[], None], rate_hz: float) -> None:
        self._cycle = cycle
        self._period_s = 1.0 / rate_hz
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="driver-stream", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        next_s = time.monotonic()
        while not self._stop.is_set():
            try:
                self._cycle()
            except Exception as error:  # kept and re-raised by the driver's next poll
                self._error = error
                return
            next_s += self._period_s
            delay = next_s - time.monotonic()
            if delay < 0:
                next_s = time.monotonic()
                delay = 0.0
            self._stop.wait(delay)

    def raise_error(self) -> None:
        """Re-raise the error that stopped the thread, if any."""
        if self._error is not None:
            raise self._error

    def stop(self) -> None:
        """Stop the thread and wait for it (at most a second)."""
        self._stop.set()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout=1.0)
