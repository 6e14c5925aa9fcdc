"""SIGINT and SIGTERM from the first moment of a run to its summary (docs/cli.md).

`bookbot run` installs an `Interrupt` before it loads anything. Its handler only notes the
first signal, so no half-done step is torn apart; the run looks at it between the steps of
start-up (tree, config, each device built) and at every tick. A signal during start-up
ends the command within one step: every device already opened is stopped and closed,
nothing else is opened, and the exit status is 130 (for SIGTERM too).
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from typing import Any

from bookbot_bt.errors import BookbotError

#: The exit status of an interrupted command, whichever signal it was.
EXIT_INTERRUPTED = 130
SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(BookbotError):
    """A signal arrived before the run began; what was opened has been stopped."""

    def __init__(self, signum: int, during: str) -> None:
        self.signum = signum
        self.during = during
        super().__init__(f"interrupted by {signal.Signals(signum).name} while {during}")


class Interrupt:
    """The first SIGINT/SIGTERM a run received (later ones are noted and ignored)."""

    def __init__(self) -> None:
        self.signal: int | None = None
        self.count = 0

    def handler(self, signum: int, _frame: Any) -> None:
        self.count += 1
        if self.signal is None:
            self.signal = signum

    @property
    def pending(self) -> bool:
        return self.signal is not None

    def check(self, during: str) -> None:
        """Raise `Interrupted` when a signal arrived (call between start-up steps)."""
        if self.signal is not None:
            raise Interrupted(self.signal, during)

    @contextlib.contextmanager
    def installed(self) -> Iterator[Interrupt]:
        """Note SIGINT and SIGTERM here while inside (main thread only; else a no-op)."""
        if threading.current_thread() is not threading.main_thread():
            yield self
            return
        previous = {sig: signal.signal(sig, self.handler) for sig in SIGNALS}
        try:
            yield self
        finally:
            # Once a signal came, the command is on its way out (exit 130): later signals
            # stay noted until the process ends, so none can cut short the closing of the
            # drivers, the recording or the interpreter's own shutdown.
            if self.signal is None:
                for sig, old in previous.items():
                    signal.signal(sig, old)
