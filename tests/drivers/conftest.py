"""Emulators on pseudo-terminals for the driver tests; each stopped after its test."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator

SERVO_IDS = (1, 2, 3, 4, 5, 6, 7)


@pytest.fixture
def sim_clock() -> SimClock:
    return SimClock()


@pytest.fixture
def servo_emulator(sim_clock: SimClock) -> Iterator[ServoBusEmulator]:
    emulator = ServoBusEmulator(SERVO_IDS, clock=sim_clock).start()
    yield emulator
    emulator.stop()


@pytest.fixture
def bus(servo_emulator: ServoBusEmulator) -> Iterator[DynamixelBus]:
    # Generous for a loaded CI machine (replies come from a thread); the late-reply test
    # sets its delay above it.
    bus = DynamixelBus(servo_emulator.port_path, timeout_s=0.1, retries=2)
    yield bus
    bus.close()
