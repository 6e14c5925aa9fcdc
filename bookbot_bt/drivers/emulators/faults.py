"""Faults an emulator injects into its replies on demand.

A test queues faults (`FaultQueue.inject`); each reply the emulator sends takes the next
one. `apply` is pure: reply bytes in, what goes on the wire (and after what delay) out.
"""

from __future__ import annotations

import enum
import threading
from collections import deque
from dataclasses import dataclass


class Fault(enum.Enum):
    """What happens to one reply."""

    CORRUPT_CRC = "corrupt_crc"  # the last byte (CRC high byte, or checksum) flipped
    LOSE_BYTES = "lose_bytes"  # bytes in the middle of the reply go missing
    EXTRA_BYTES = "extra_bytes"  # garbage before the reply
    LATE = "late"  # the reply comes after a delay longer than the timeout
    NO_REPLY = "no_reply"  # the reply never comes


#: The garbage an EXTRA_BYTES fault puts before a reply (a false start of a header).
GARBAGE = b"\x00\xff\xff\xfd\x13\xaa"


@dataclass(frozen=True)
class Outgoing:
    """Bytes to write after ``delay_s`` seconds."""

    data: bytes
    delay_s: float = 0.0


def apply(
    fault: Fault | None, reply: bytes, *, late_s: float = 0.2, corrupt_at: int = -1
) -> Outgoing | None:
    """What ``fault`` makes of ``reply``: None when nothing is sent.

    ``corrupt_at`` is the index of the checksum byte CORRUPT_CRC flips (-1: the CRC's
    high byte of a Dynamixel packet; -3: the last checksum digit before an ODrive's CRLF).
    """
    if fault is None:
        return Outgoing(reply)
    if fault is Fault.NO_REPLY:
        return None
    if fault is Fault.LATE:
        return Outgoing(reply, late_s)
    if fault is Fault.CORRUPT_CRC:
        index = corrupt_at % len(reply)
        flipped = reply[index] ^ (0x5A if corrupt_at == -1 else 0x01)
        return Outgoing(reply[:index] + bytes((flipped,)) + reply[index + 1 :])
    if fault is Fault.LOSE_BYTES:
        middle = len(reply) // 2
        return Outgoing(reply[:middle] + reply[middle + 2 :])
    return Outgoing(GARBAGE + reply)


class FaultQueue:
    """Faults waiting for the next replies (thread-safe)."""

    def __init__(self) -> None:
        self._queue: deque[Fault] = deque()
        self._lock = threading.Lock()
        self.late_s = 0.2
        self.corrupt_at = -1

    def inject(self, fault: Fault, count: int = 1) -> None:
        """Apply ``fault`` to the next ``count`` replies."""
        with self._lock:
            self._queue.extend([fault] * count)

    def clear(self) -> None:
        with self._lock:
            self._queue.clear()

    def __len__(self) -> int:
        with self._lock:
            return len(self._queue)

    def next(self) -> Fault | None:
        """The fault for the next reply, or None."""
        with self._lock:
            return self._queue.popleft() if self._queue else None
