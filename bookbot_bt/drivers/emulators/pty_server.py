"""An emulated device behind a pseudo-terminal, opened by drivers like a real port.

`PtyServer` owns both ends of an ``os.openpty()`` pair; a daemon thread reads what the
driver writes on the slave end (`port_path`), hands it to `handle` and writes the replies,
after the injected faults (`faults`) have had their way. `vanish()` closes the terminal as
if the cable were pulled: the driver's next read or write fails.
"""

from __future__ import annotations

import contextlib
import os
import select
import threading
import time
import tty
from typing import TypeVar

from bookbot_bt.drivers.emulators.faults import FaultQueue, Outgoing, apply

ServerT = TypeVar("ServerT", bound="PtyServer")


class PtyServer:
    """Serve a device model on a pseudo-terminal; subclasses implement `handle`."""

    #: Seconds the loop waits for input before it checks whether to stop.
    POLL_S = 0.05

    def __init__(self, name: str = "emulator", *, wire_baudrate: int | None = None) -> None:
        self.name = name
        self.faults = FaultQueue()
        #: When set, each request and reply takes its time on the wire (10 bits a byte).
        self.wire_baudrate = wire_baudrate
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.port_path = os.ttyname(self._slave)
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._busy = False  # between taking bytes off the terminal and answering them
        self.received = 0

    def handle(self, data: bytes) -> list[bytes]:
        """The replies to the bytes ``data`` that just arrived (may be a partial request)."""
        raise NotImplementedError

    def start(self: ServerT) -> ServerT:
        """Start serving in a daemon thread; returns self."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._serve, name=self.name, daemon=True)
            self._thread.start()
        return self

    def stop(self) -> None:
        """Stop serving and close the terminal (idempotent)."""
        self._stop.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=2.0)
        self._close()

    def vanish(self) -> None:
        """Close the terminal now, as if the adapter were unplugged."""
        self._stop.set()
        self._close()

    def settle(self, timeout_s: float = 2.0) -> None:
        """Wait until every byte written to the terminal so far has been handled.

        Writes without a reply (a sync write) reach the model asynchronously; a test that
        inspects the model right after one calls this first.
        """
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.running:
            master = self._master
            if master < 0:
                return
            try:
                pending, _, _ = select.select([master], [], [], 0)
            except (OSError, ValueError):
                return
            if not pending and not self._busy:
                return
            time.sleep(0.001)

    @property
    def running(self) -> bool:
        return not self._stop.is_set()

    def _close(self) -> None:
        with self._lock:
            for fd in (self._master, self._slave):
                if fd >= 0:
                    with contextlib.suppress(OSError):
                        os.close(fd)
            self._master = self._slave = -1

    def _serve(self) -> None:
        while not self._stop.is_set():
            master = self._master
            if master < 0:
                return
            try:
                ready, _, _ = select.select([master], [], [], self.POLL_S)
                if not ready:
                    continue
                self._busy = True
                data = os.read(master, 4096)
            except (OSError, ValueError):
                return
            try:
                if data and not self._answer(data):
                    return
            finally:
                self._busy = False

    def _answer(self, data: bytes) -> bool:
        """Handle ``data`` and send the replies; False when the terminal went away."""
        self.received += len(data)
        self._wire(len(data))
        for reply in self.handle(data):
            outgoing = apply(
                self.faults.next(),
                reply,
                late_s=self.faults.late_s,
                corrupt_at=self.faults.corrupt_at,
            )
            if outgoing is not None and not self._send(outgoing):
                return False
        return True

    def _wire(self, size: int) -> None:
        """Wait the time ``size`` bytes take on a wire at ``wire_baudrate``."""
        if self.wire_baudrate:
            end = time.perf_counter() + size * 10 / self.wire_baudrate
            while time.perf_counter() < end:  # sleep() overshoots by far more than 100 µs
                time.sleep(0)

    def _send(self, outgoing: Outgoing) -> bool:
        if outgoing.delay_s and self._stop.wait(outgoing.delay_s):
            return False
        self._wire(len(outgoing.data))
        with self._lock:
            if self._master < 0:
                return False
            try:
                os.write(self._master, outgoing.data)
            except OSError:
                return False
        return True
