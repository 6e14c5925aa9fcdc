"""Dynamixel Protocol 2.0: the pure packet codec and the bus over a serial port."""

from bookbot_bt.drivers.dynamixel.bus import BusStats, DynamixelBus
from bookbot_bt.drivers.dynamixel.crc import CRC_TABLE, crc16
from bookbot_bt.drivers.dynamixel.packet import (
    ALERT_BIT,
    BROADCAST_ID,
    CrcMismatch,
    Instruction,
    Packet,
    PacketError,
    decode,
    describe_error,
    encode_instruction,
    encode_status,
    stuff,
    unstuff,
)
from bookbot_bt.drivers.dynamixel.reader import PacketReader

__all__ = [
    "ALERT_BIT",
    "BROADCAST_ID",
    "CRC_TABLE",
    "BusStats",
    "CrcMismatch",
    "DynamixelBus",
    "Instruction",
    "Packet",
    "PacketError",
    "PacketReader",
    "crc16",
    "decode",
    "describe_error",
    "encode_instruction",
    "encode_status",
    "stuff",
    "unstuff",
]
