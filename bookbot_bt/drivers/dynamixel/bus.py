"""A Dynamixel Protocol 2.0 bus over a serial port built from a URL.

Each call is one transaction: the instruction is written, the replies are framed by a
`PacketReader` as they arrive, and a transaction that gets no reply, a short one or a bad
CRC within ``timeout_s`` is retried ``retries`` times before `DriverTimeout` or
`ChecksumError`. A reply whose error byte carries an error number raises `HardwareFault`
with the id and the bits; the hardware-alert bit does not fail the call but is remembered
in `alerts` so that a driver reads the hardware error status. A port that goes away raises
`DriverError`. Calls are serialised by a lock, so an arm and a gripper may share a bus.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import serial

from bookbot_bt.drivers.dynamixel import packet as pk
from bookbot_bt.drivers.dynamixel.control_table import FIRMWARE_VERSION
from bookbot_bt.drivers.dynamixel.reader import PacketReader
from bookbot_bt.drivers.errors import ChecksumError, DriverError, DriverTimeout, HardwareFault
from bookbot_bt.drivers.ports import open_port


@dataclass
class BusStats:
    """Counters of what went wrong on the bus (for tests, the device check, the bench)."""

    transactions: int = 0
    retries: int = 0
    timeouts: int = 0
    crc_errors: int = 0
    discarded_bytes: int = 0


class DynamixelBus:
    """Ping, read, write, sync read/write and reboot servos on one serial line."""

    def __init__(
        self,
        url: str,
        baudrate: int = 1_000_000,
        timeout_s: float = 0.05,
        *,
        retries: int = 2,
        device: str = "dynamixel",
    ) -> None:
        self.url = url
        self.timeout_s = timeout_s
        self.retries = retries
        self.device = device
        self.stats = BusStats()
        #: Ids whose last status packet carried the hardware-alert bit.
        self.alerts: set[int] = set()
        self._reader = PacketReader()
        self._lock = threading.RLock()
        self._close_hooks: list[Callable[[], None]] = []
        self._users = 0
        self._port: serial.Serial | None = open_port(
            url, baudrate=baudrate, timeout_s=timeout_s, device=device
        )

    # -- the fixed API ------------------------------------------------------------------

    def ping(self, device_id: int) -> int:
        """The model number of servo ``device_id``."""
        return self.ping_info(device_id)[0]

    def ping_info(self, device_id: int) -> tuple[int, int]:
        """The model number and firmware version of servo ``device_id``."""
        reply = self._transact(pk.ping(device_id), [device_id], 3)[device_id]
        return pk.from_le(reply.params[:2]), reply.params[2]

    def read(
        self, device_id: int, address: int, length: int, *, retries: int | None = None
    ) -> bytes:
        """``length`` bytes of the control table of ``device_id`` at ``address``.

        ``retries`` overrides the bus's own count for this call (a stop reading servo
        after servo uses 0, so that a dead one costs one timeout, not three).
        """
        request = pk.read(device_id, address, length)
        return self._transact(request, [device_id], length, retries=retries)[device_id].params

    def write(self, device_id: int, address: int, data: bytes) -> None:
        """Write ``data`` at ``address`` and wait for the servo's acknowledgement."""
        self._transact(pk.write(device_id, address, data), [device_id], 0)

    def sync_read(self, ids: Iterable[int], address: int, length: int) -> dict[int, bytes]:
        """The same ``length`` bytes at ``address`` from every servo of ``ids``, one request."""
        order = list(ids)
        replies = self._transact(pk.sync_read(order, address, length), order, length)
        return {device_id: replies[device_id].params for device_id in order}

    def sync_write(self, address: int, data: Mapping[int, bytes]) -> None:
        """Write each id's bytes at ``address`` in one broadcast (no reply)."""
        if data:
            self._transact(pk.sync_write(address, dict(data)), [], 0)

    def reboot(self, device_id: int) -> None:
        """Reboot servo ``device_id`` (clears its hardware error; torque comes up off)."""
        self._transact(pk.reboot(device_id), [device_id], 0)

    # -- extras -------------------------------------------------------------------------

    def firmware(self, device_id: int) -> int:
        """The firmware version of ``device_id``."""
        return self.read(device_id, FIRMWARE_VERSION.address, 1)[0]

    def attach(self) -> None:
        """Count one more driver using this bus (an arm and a gripper may share it)."""
        with self._lock:
            self._users += 1

    def detach(self) -> None:
        """A driver is done with the bus; the last one out closes it."""
        with self._lock:
            self._users -= 1
            last = self._users <= 0
        if last:
            self.close()

    def add_close_hook(self, hook: Callable[[], None]) -> None:
        """Call ``hook`` after the port is closed (an emulator to stop with it)."""
        self._close_hooks.append(hook)

    @property
    def is_open(self) -> bool:
        return self._port is not None

    def close(self) -> None:
        """Close the port (idempotent)."""
        with self._lock:
            port, self._port = self._port, None
            if port is not None:
                with contextlib.suppress(serial.SerialException, OSError):
                    port.close()
            hooks, self._close_hooks = self._close_hooks, []
        for hook in hooks:
            hook()

    # -- one transaction ----------------------------------------------------------------

    def _transact(
        self, request: bytes, ids: list[int], length: int, *, retries: int | None = None
    ) -> dict[int, pk.Packet]:
        with self._lock:
            self.stats.transactions += 1
            last: DriverError | None = None
            for attempt in range((self.retries if retries is None else retries) + 1):
                if attempt:
                    self.stats.retries += 1
                try:
                    return self._attempt(request, ids, length)
                except (DriverTimeout, ChecksumError) as error:
                    last = error
            assert last is not None
            raise last

    def _port_or_fail(self) -> serial.Serial:
        if self._port is None:
            raise DriverError(f"the bus {self.url} is closed", device=self.device)
        return self._port

    def _attempt(self, request: bytes, ids: list[int], length: int) -> dict[int, pk.Packet]:
        port = self._port_or_fail()
        self._reader.clear()
        try:
            if port.in_waiting:
                port.reset_input_buffer()
            port.write(request)
        except (serial.SerialException, OSError) as error:
            raise DriverError(f"port {self.url} lost: {error}", device=self.device) from error
        if not ids:
            return {}
        replies: dict[int, pk.Packet] = {}
        bad_crc = 0
        size = 11 + length  # one status packet without stuffing
        deadline = time.monotonic() + self.timeout_s * (len(ids) + 1)
        while len(replies) < len(ids):
            want = size * (len(ids) - len(replies)) - self._reader.pending
            try:
                data = port.read(max(want, 1))
            except (serial.SerialException, OSError) as error:
                raise DriverError(f"port {self.url} lost: {error}", device=self.device) from error
            for item in self._reader.feed(data):
                if isinstance(item, pk.PacketError):
                    bad_crc += isinstance(item, pk.CrcMismatch)
                    continue
                if not item.is_status or item.device_id not in ids:
                    continue
                if item.error_number:  # an error status carries no data: raise at once
                    self._check(item)
                if len(item.params) == length:
                    self._check(item)
                    replies[item.device_id] = item
            if not data or time.monotonic() > deadline:
                break
        self.stats.discarded_bytes = self._reader.discarded
        if len(replies) == len(ids):
            return replies
        missing = [device_id for device_id in ids if device_id not in replies]
        if bad_crc:
            self.stats.crc_errors += 1
            raise ChecksumError(
                f"bad CRC in the reply of id {missing[0]} after {self.retries} retries",
                device=self.device,
            )
        self.stats.timeouts += 1
        raise DriverTimeout(
            f"no reply from id {', '.join(map(str, missing))} within {self.timeout_s:g} s "
            f"after {self.retries} retries",
            device=self.device,
        )

    def _check(self, reply: pk.Packet) -> None:
        if reply.alert:
            self.alerts.add(reply.device_id)
        else:
            self.alerts.discard(reply.device_id)
        if reply.error_number == 0x03:  # the servo saw a bad CRC: worth a retry
            raise ChecksumError(
                f"id {reply.device_id} reported a CRC error in the instruction",
                device=self.device,
            )
        if reply.error_number:
            raise HardwareFault(
                f"id {reply.device_id} answered: {reply.error_text()}",
                device=self.device,
                device_id=reply.device_id,
                error_bits=reply.error,
            )
