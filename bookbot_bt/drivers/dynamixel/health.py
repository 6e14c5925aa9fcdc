"""Turning a servo's hardware-alert bit into a `HardwareFault` that says what is wrong."""

from __future__ import annotations

from collections.abc import Iterable

from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.dynamixel.control_table import (
    HARDWARE_ERROR_STATUS,
    describe_hardware_error,
)
from bookbot_bt.drivers.errors import HardwareFault


def raise_on_alert(
    bus: DynamixelBus, ids: Iterable[int], *, device: str, names: dict[int, str]
) -> None:
    """Raise `HardwareFault` (id, hardware error bits) for the first alerting servo of ``ids``."""
    for device_id in ids:
        if device_id in bus.alerts:
            bits = bus.read(device_id, HARDWARE_ERROR_STATUS.address, 1)[0]
            joint = names.get(device_id, f"servo {device_id}")
            raise HardwareFault(
                f"{joint}: {describe_hardware_error(bits)} (reboot the servo to clear it)",
                device=device,
                device_id=device_id,
                error_bits=bits,
            )
