"""Dynamixel Protocol 2.0 packets as pure functions: bytes in, packets out.

An instruction packet is ``FF FF FD 00 | id | length (2, LE) | instruction | params | CRC``;
a status packet has instruction 0x55 and an error byte before its parameters. ``length``
counts the instruction, the error byte (status only), the stuffed parameters and the CRC.
Inside the body, every ``FF FF FD`` is followed by a stuffing byte ``FD`` so that the
header never appears within a packet.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from bookbot_bt.drivers.dynamixel.crc import crc16

HEADER = b"\xff\xff\xfd\x00"
BROADCAST_ID = 0xFE
STATUS = 0x55
MAX_ID = 252
#: Longest length field this driver accepts (a sanity bound for resynchronising).
MAX_LENGTH = 1024


class Instruction(enum.IntEnum):
    """Instruction codes of Protocol 2.0."""

    PING = 0x01
    READ = 0x02
    WRITE = 0x03
    REG_WRITE = 0x04
    ACTION = 0x05
    FACTORY_RESET = 0x06
    REBOOT = 0x08
    CLEAR = 0x10
    STATUS = 0x55
    SYNC_READ = 0x82
    SYNC_WRITE = 0x83
    BULK_READ = 0x92
    BULK_WRITE = 0x93


#: Bit 7 of the error byte: the device has a hardware error (read address 70 for which).
ALERT_BIT = 0x80

#: The error numbers of the low 7 bits of a status packet's error byte.
ERROR_NAMES = {
    0x01: "result fail",
    0x02: "instruction error",
    0x03: "CRC error",
    0x04: "data range error",
    0x05: "data length error",
    0x06: "data limit error",
    0x07: "access error",
}


class PacketError(ValueError):
    """Bytes that are not a valid packet (bad header, length or CRC)."""


class CrcMismatch(PacketError):
    """A packet whose CRC does not match its contents; ``device_id`` is its (unsure) id."""

    def __init__(self, message: str, device_id: int = -1) -> None:
        super().__init__(message)
        self.device_id = device_id


def stuff(body: bytes) -> bytes:
    """Insert ``FD`` after every ``FF FF FD`` of ``body`` (instruction and parameters)."""
    return body.replace(b"\xff\xff\xfd", b"\xff\xff\xfd\xfd")


def unstuff(body: bytes) -> bytes:
    """Remove the stuffing bytes that `stuff` added."""
    return body.replace(b"\xff\xff\xfd\xfd", b"\xff\xff\xfd")


def _frame(device_id: int, body: bytes) -> bytes:
    if not 0 <= device_id <= BROADCAST_ID:
        raise ValueError(f"device id must be 0..{BROADCAST_ID}, got {device_id}")
    stuffed = stuff(body)
    length = len(stuffed) + 2
    if length > 0xFFFF:
        raise ValueError(f"packet too long ({length} bytes)")
    packet = HEADER + bytes((device_id, length & 0xFF, length >> 8)) + stuffed
    crc = crc16(packet)
    return packet + bytes((crc & 0xFF, crc >> 8))


def encode_instruction(device_id: int, instruction: int, params: bytes = b"") -> bytes:
    """The bytes of an instruction packet, stuffed and with its CRC."""
    return _frame(device_id, bytes((instruction,)) + bytes(params))


def encode_status(device_id: int, error: int = 0, params: bytes = b"") -> bytes:
    """The bytes of a status packet (what a servo answers)."""
    return _frame(device_id, bytes((STATUS, error)) + bytes(params))


@dataclass(frozen=True)
class Packet:
    """A decoded packet: ``instruction`` is 0x55 for a status packet."""

    device_id: int
    instruction: int
    params: bytes
    error: int = 0

    @property
    def is_status(self) -> bool:
        return self.instruction == STATUS

    @property
    def alert(self) -> bool:
        """Whether the hardware-alert bit is set (status packets)."""
        return bool(self.error & ALERT_BIT)

    @property
    def error_number(self) -> int:
        """The error number (low 7 bits of the error byte); 0 when all went well."""
        return self.error & 0x7F

    def error_text(self) -> str:
        """The error byte in words ("data limit error, hardware alert"), "" when clear."""
        return describe_error(self.error)


def describe_error(error: int) -> str:
    """An error byte in words."""
    parts = []
    number = error & 0x7F
    if number:
        parts.append(ERROR_NAMES.get(number, f"error 0x{number:02x}"))
    if error & ALERT_BIT:
        parts.append("hardware alert")
    return ", ".join(parts)


def packet_length(header: bytes) -> int:
    """Total bytes of the packet whose first 7 bytes are ``header``."""
    if len(header) < 7 or header[:4] != HEADER:
        raise PacketError("not a packet header")
    length = header[5] | (header[6] << 8)
    if not 3 <= length <= MAX_LENGTH:
        raise PacketError(f"implausible length {length}")
    return 7 + length


def decode(packet: bytes) -> Packet:
    """Decode one whole packet; `CrcMismatch` or `PacketError` when it is not valid."""
    total = packet_length(packet[:7])
    if len(packet) != total:
        raise PacketError(f"expected {total} bytes, got {len(packet)}")
    expected = crc16(packet[:-2])
    received = packet[-2] | (packet[-1] << 8)
    if expected != received:
        raise CrcMismatch(f"CRC 0x{received:04x}, expected 0x{expected:04x}", packet[4])
    body = unstuff(packet[7:-2])
    if not body:
        raise PacketError("no instruction")
    instruction = body[0]
    if instruction == STATUS:
        if len(body) < 2:
            raise PacketError("status packet without its error byte")
        return Packet(packet[4], STATUS, body[2:], body[1])
    return Packet(packet[4], instruction, body[1:])


# -- instruction parameters -----------------------------------------------------------


def le(value: int, size: int) -> bytes:
    """``value`` as ``size`` little-endian bytes (two's complement when negative)."""
    return (value & ((1 << (8 * size)) - 1)).to_bytes(size, "little")


def from_le(data: bytes, *, signed: bool = False) -> int:
    """The little-endian integer in ``data``."""
    return int.from_bytes(data, "little", signed=signed)


def ping(device_id: int) -> bytes:
    """A ping instruction."""
    return encode_instruction(device_id, Instruction.PING)


def read(device_id: int, address: int, length: int) -> bytes:
    """A read of ``length`` bytes from ``address``."""
    return encode_instruction(device_id, Instruction.READ, le(address, 2) + le(length, 2))


def write(device_id: int, address: int, data: bytes) -> bytes:
    """A write of ``data`` at ``address``."""
    return encode_instruction(device_id, Instruction.WRITE, le(address, 2) + bytes(data))


def reboot(device_id: int) -> bytes:
    """A reboot instruction."""
    return encode_instruction(device_id, Instruction.REBOOT)


def sync_read(ids: list[int] | tuple[int, ...], address: int, length: int) -> bytes:
    """One broadcast read of the same ``length`` bytes at ``address`` from every id."""
    return encode_instruction(
        BROADCAST_ID, Instruction.SYNC_READ, le(address, 2) + le(length, 2) + bytes(ids)
    )


def sync_write(address: int, data: dict[int, bytes]) -> bytes:
    """One broadcast write of each id's ``data`` (all the same length) at ``address``."""
    sizes = {len(value) for value in data.values()}
    if len(sizes) != 1:
        raise ValueError("sync write needs data of one length for every id")
    (size,) = sizes
    params = le(address, 2) + le(size, 2)
    params += b"".join(bytes((device_id,)) + bytes(value) for device_id, value in data.items())
    return encode_instruction(BROADCAST_ID, Instruction.SYNC_WRITE, params)
