"""The CRC-16 of Dynamixel Protocol 2.0: polynomial 0x8005, initial value 0, not reflected.

The checksum covers the whole packet from the header to the last parameter (after byte
stuffing) and is sent low byte first.
"""

from __future__ import annotations

POLYNOMIAL = 0x8005


def _make_table(polynomial: int) -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ polynomial) if crc & 0x8000 else (crc << 1)
        table.append(crc & 0xFFFF)
    return tuple(table)


#: The 256-entry lookup table of the protocol's CRC (the table the ROBOTIS docs print).
CRC_TABLE = _make_table(POLYNOMIAL)


def crc16(data: bytes | bytearray | memoryview, crc: int = 0) -> int:
    """The protocol's CRC-16 of ``data``, continuing from ``crc``."""
    table = CRC_TABLE
    for byte in data:
        crc = ((crc << 8) ^ table[((crc >> 8) ^ byte) & 0xFF]) & 0xFFFF
    return crc
