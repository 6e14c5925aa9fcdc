"""The X-series control table (XM430, XL430, XC330...): addresses and sizes used here."""

from __future__ import annotations

from typing import NamedTuple


class Item(NamedTuple):
    """One control-table entry: its address and size in bytes."""

    address: int
    size: int
    signed: bool = False


MODEL_NUMBER = Item(0, 2)
FIRMWARE_VERSION = Item(6, 1)
ID = Item(7, 1)
OPERATING_MODE = Item(11, 1)
CURRENT_LIMIT = Item(38, 2)
MAX_POSITION_LIMIT = Item(48, 4)
MIN_POSITION_LIMIT = Item(52, 4)
TORQUE_ENABLE = Item(64, 1)
HARDWARE_ERROR_STATUS = Item(70, 1)
GOAL_CURRENT = Item(102, 2, signed=True)
PROFILE_ACCELERATION = Item(108, 4)
PROFILE_VELOCITY = Item(112, 4)
GOAL_POSITION = Item(116, 4, signed=True)
MOVING = Item(122, 1)
PRESENT_CURRENT = Item(126, 2, signed=True)
PRESENT_VELOCITY = Item(128, 4, signed=True)
PRESENT_POSITION = Item(132, 4, signed=True)
#: Size of the emulated table (through present temperature at 146).
TABLE_SIZE = 147
#: First address of the RAM area; writes below it need torque off.
RAM_START = 64

#: Operating modes (address 11).
MODE_POSITION = 3
MODE_CURRENT_BASED_POSITION = 5

TICKS_PER_TURN = 4096
#: Units of present velocity and profile velocity: 0.229 rev/min per LSB.
VELOCITY_UNIT_RPM = 0.229
#: Units of present/goal current on XM430: 2.69 mA per LSB.
CURRENT_UNIT_MA = 2.69

#: Hardware error status bits (address 70).
HARDWARE_ERROR_BITS = {
    0x01: "input voltage error",
    0x04: "overheating",
    0x08: "motor encoder error",
    0x10: "electrical shock",
    0x20: "overload",
}

#: Model numbers of some X-series servos (address 0).
MODEL_NAMES = {
    1020: "XM430-W350",
    1030: "XM430-W210",
    1060: "XL430-W250",
    1200: "XC330-M288",
    1120: "XM540-W270",
    1010: "XH430-W350",
}


def describe_hardware_error(bits: int) -> str:
    """Hardware error status bits in words ("overload, overheating")."""
    names = [name for bit, name in HARDWARE_ERROR_BITS.items() if bits & bit]
    unknown = bits & ~sum(HARDWARE_ERROR_BITS)
    if unknown:
        names.append(f"bits 0x{unknown:02x}")
    return ", ".join(names) or "none"
