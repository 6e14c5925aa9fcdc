"""A stream that a reader may close: output stops, the run goes on (`bookbot run | head`)."""

from __future__ import annotations

import contextlib
import os
import sys
from typing import IO, Any


class GuardedStream:
    """Wraps an output stream; the first write or flush that fails silences it for good.

    A closed pipe, a full disk (/dev/full) or a closed stdout must not stop the robot.
    When the stream is the process's stdout, its descriptor is pointed at /dev/null so that
    the interpreter's own flush at exit does not fail either.
    """

    def __init__(self, stream: IO[str] | None) -> None:
        self.stream = stream
        self.broken = stream is None

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                assert self.stream is not None
                self.stream.write(text)
            except (OSError, ValueError):  # broken pipe, no space, closed file
                self._silence()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                assert self.stream is not None
                self.stream.flush()
            except (OSError, ValueError):
                self._silence()

    def isatty(self) -> bool:
        if self.broken or self.stream is None:
            return False
        try:
            return bool(self.stream.isatty())
        except (OSError, ValueError):
            return False

    def __getattr__(self, name: str) -> Any:
        return getattr(self.stream, name)

    def _silence(self) -> None:
        self.broken = True
        silence_stdout(self.stream)


def silence_stdout(stream: Any) -> None:
    """Point ``stream``'s descriptor at /dev/null if it is the process's stdout."""
    if stream is None or stream is not sys.stdout:
        return
    with contextlib.suppress(OSError, ValueError, AttributeError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, stream.fileno())
        os.close(null)
