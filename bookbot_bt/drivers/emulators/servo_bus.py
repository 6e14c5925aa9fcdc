"""An emulated bus of X-series servos (Protocol 2.0) served on a pseudo-terminal.

It answers ping, read, write, sync read, sync write and reboot for each of its ids the way
the servos do: one status packet per servo, in the order the sync read lists them, with the
error byte set by the servo model. Faults (`PtyServer.faults`) apply to each status packet;
an instruction with a bad CRC (or one `corrupt_requests` marks) draws a CRC error status.
"""

from __future__ import annotations

import threading
from collections.abc import Iterable

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.dynamixel import packet as pk
from bookbot_bt.drivers.dynamixel.reader import PacketReader
from bookbot_bt.drivers.emulators.pty_server import PtyServer
from bookbot_bt.drivers.emulators.xservo import ERR_DATA_LENGTH, XServo

#: Error number of an instruction the emulator does not know.
ERR_INSTRUCTION = 0x02
#: Error number of an instruction that arrived with a bad CRC.
ERR_CRC = 0x03


class ServoBusModel:
    """The servos on a bus and their answers to packets (no port: pure but for time)."""

    def __init__(self, ids: Iterable[int], *, clock: Clock | None = None) -> None:
        self.clock: Clock = clock if clock is not None else WallClock()
        now = self.clock.now()
        self.servos = {device_id: XServo(device_id, now_s=now) for device_id in ids}
        self.lock = threading.Lock()
        self.requests = 0
        #: Servos that obey every instruction but whose replies never arrive (a broken
        #: return line): what a stop must handle without reading them.
        self.muted: set[int] = set()

    def answer(self, request: pk.Packet) -> list[bytes]:
        """The status packets that ``request`` draws."""
        with self.lock:
            self.requests += 1
            self.advance_locked()
            replies = self._answer(request)
            return [reply for reply in replies if reply[4] not in self.muted]  # [4]: the id

    def advance_locked(self) -> None:
        """Advance every servo to the clock's time (the caller holds ``lock``)."""
        now = self.clock.now()
        for servo in self.servos.values():
            servo.advance(now)

    def _status(self, servo: XServo, error: int = 0, params: bytes = b"") -> bytes:
        return pk.encode_status(servo.device_id, error | servo.error_byte, params)

    def _answer(self, request: pk.Packet) -> list[bytes]:
        code, params = request.instruction, request.params
        if code == pk.Instruction.SYNC_READ and request.device_id == pk.BROADCAST_ID:
            address, length = pk.from_le(params[:2]), pk.from_le(params[2:4])
            replies = []
            for device_id in params[4:]:
                servo = self.servos.get(device_id)
                if servo is not None:
                    error, data = servo.read(address, length)
                    replies.append(self._status(servo, error, data))
            return replies
        if code == pk.Instruction.SYNC_WRITE and request.device_id == pk.BROADCAST_ID:
            address, length = pk.from_le(params[:2]), pk.from_le(params[2:4])
            body = params[4:]
            for start in range(0, len(body) - length, length + 1):
                servo = self.servos.get(body[start])
                if servo is not None:
                    servo.write(address, body[start + 1 : start + 1 + length])
            return []
        if request.device_id == pk.BROADCAST_ID:
            if code == pk.Instruction.PING:
                return [self._ping(servo) for servo in self.servos.values()]
            return []
        target = self.servos.get(request.device_id)
        if target is None:
            return []
        if code == pk.Instruction.PING:
            return [self._ping(target)]
        if code == pk.Instruction.READ:
            if len(params) != 4:
                return [self._status(target, ERR_DATA_LENGTH)]
            error, data = target.read(pk.from_le(params[:2]), pk.from_le(params[2:4]))
            return [self._status(target, error, data)]
        if code == pk.Instruction.WRITE:
            if len(params) < 3:
                return [self._status(target, ERR_DATA_LENGTH)]
            return [self._status(target, target.write(pk.from_le(params[:2]), params[2:]))]
        if code == pk.Instruction.REBOOT:
            target.reboot()
            return [self._status(target)]
        return [self._status(target, ERR_INSTRUCTION)]

    def _ping(self, servo: XServo) -> bytes:
        model = servo.table[0:2]
        firmware = servo.table[6:7]
        return self._status(servo, 0, bytes(model + firmware))


class ServoBusEmulator(PtyServer):
    """A `ServoBusModel` behind a pseudo-terminal (`port_path`)."""

    def __init__(
        self,
        ids: Iterable[int],
        *,
        clock: Clock | None = None,
        name: str = "dynamixel",
        wire_baudrate: int | None = None,
    ) -> None:
        super().__init__(name, wire_baudrate=wire_baudrate)
        self.model = ServoBusModel(ids, clock=clock)
        self._reader = PacketReader()
        self._corrupt = 0

    @property
    def servos(self) -> dict[int, XServo]:
        return self.model.servos

    def overload(self, device_id: int) -> None:
        """Trip the overload error of one servo (the alert bit on its every reply)."""
        with self.model.lock:
            self.model.servos[device_id].overload()

    def mute(self, device_id: int, muted: bool = True) -> None:
        """Let one servo obey instructions but never reply (a broken return line)."""
        with self.model.lock:
            if muted:
                self.model.muted.add(device_id)
            else:
                self.model.muted.discard(device_id)

    def advance(self) -> None:
        """Bring every servo to the clock's time now (motion is otherwise lazy), once every
        instruction sent so far has been obeyed."""
        self.settle()
        with self.model.lock:
            self.model.advance_locked()

    def corrupt_requests(self, count: int = 1) -> None:
        """Treat the next ``count`` instructions as if they arrived with a bad CRC."""
        with self.model.lock:
            self._corrupt += count

    def handle(self, data: bytes) -> list[bytes]:
        replies: list[bytes] = []
        for item in self._reader.feed(data):
            if isinstance(item, pk.Packet) and not item.is_status:
                if self._corrupt and item.device_id in self.model.servos:
                    with self.model.lock:
                        self._corrupt -= 1
                    replies.append(pk.encode_status(item.device_id, ERR_CRC))
                    continue
                replies.extend(self.model.answer(item))
            elif isinstance(item, pk.CrcMismatch) and item.device_id in self.model.servos:
                replies.append(pk.encode_status(item.device_id, ERR_CRC))  # as a servo does
        return replies
