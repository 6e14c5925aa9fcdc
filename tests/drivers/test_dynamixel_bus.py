"""DynamixelBus through the X-series emulator over a pseudo-terminal, with faults."""

from __future__ import annotations

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.dynamixel.packet import le
from bookbot_bt.drivers.emulators.faults import Fault
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
from bookbot_bt.drivers.errors import ChecksumError, DriverError, DriverTimeout, HardwareFault


def test_ping_read_write(bus: DynamixelBus) -> None:
    assert bus.ping(3) == 1020
    assert bus.ping_info(3) == (1020, 46)
    bus.write(3, ct.TORQUE_ENABLE.address, b"\x01")
    assert bus.read(3, ct.TORQUE_ENABLE.address, 1) == b"\x01"


def test_sync_read_and_sync_write_cover_every_id(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    ids = [1, 2, 3, 4, 5, 6, 7]
    bus.sync_write(ct.TORQUE_ENABLE.address, {i: b"\x01" for i in ids})
    bus.sync_write(ct.GOAL_POSITION.address, {i: le(2048 + 100 * i, 4) for i in ids})
    bus.ping(1)  # a reply: the writes before it were served at this simulated time
    sim_clock.advance(5.0)
    positions = bus.sync_read(ids, ct.PRESENT_POSITION.address, 4)
    assert list(positions) == ids
    assert {i: int.from_bytes(v, "little") for i, v in positions.items()} == {
        i: 2048 + 100 * i for i in ids
    }


def test_unknown_id_times_out_after_the_retries(bus: DynamixelBus) -> None:
    with pytest.raises(DriverTimeout, match="id 40"):
        bus.ping(40)
    assert bus.stats.retries == 2 and bus.stats.timeouts == 3  # attempts that timed out


@pytest.mark.parametrize(
    "fault", [Fault.CORRUPT_CRC, Fault.LOSE_BYTES, Fault.EXTRA_BYTES, Fault.NO_REPLY, Fault.LATE]
)
def test_one_fault_is_survived_by_a_retry(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator, fault: Fault
) -> None:
    servo_emulator.faults.late_s = 0.15  # later than the bus timeout (0.1 s)
    servo_emulator.faults.inject(fault)
    assert bus.ping(1) == 1020
    if fault is Fault.EXTRA_BYTES:
        assert bus.stats.retries == 0 and bus.stats.discarded_bytes > 0
    elif fault is Fault.LATE:  # the emulator is busy being late: the retries may queue
        assert 1 <= bus.stats.retries <= bus.retries
    else:
        assert bus.stats.retries == 1


def test_persistent_bad_crc_raises_checksum_error(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator
) -> None:
    servo_emulator.faults.inject(Fault.CORRUPT_CRC, count=3)
    with pytest.raises(ChecksumError, match="id 2"):
        bus.read(2, ct.PRESENT_POSITION.address, 4)
    assert bus.read(2, ct.PRESENT_POSITION.address, 4) == le(2048, 4)


def test_persistent_silence_raises_timeout(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator
) -> None:
    servo_emulator.faults.inject(Fault.NO_REPLY, count=3)
    with pytest.raises(DriverTimeout):
        bus.sync_read([1], ct.PRESENT_POSITION.address, 4)


def test_device_error_raises_hardware_fault_with_bits(bus: DynamixelBus) -> None:
    bus.write(1, ct.TORQUE_ENABLE.address, b"\x01")
    with pytest.raises(HardwareFault) as caught:
        bus.write(1, ct.OPERATING_MODE.address, b"\x05")  # EEPROM with torque on
    assert caught.value.device_id == 1 and caught.value.error_bits == 0x07
    assert "access error" in str(caught.value)


def test_alert_bit_is_remembered_until_reboot(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator
) -> None:
    servo_emulator.overload(4)
    assert bus.read(4, ct.HARDWARE_ERROR_STATUS.address, 1) == b"\x20"
    assert 4 in bus.alerts
    bus.reboot(4)
    assert bus.read(4, ct.HARDWARE_ERROR_STATUS.address, 1) == b"\x00"
    assert 4 not in bus.alerts


def test_vanished_port_raises_driver_error(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator
) -> None:
    servo_emulator.vanish()
    with pytest.raises(DriverError) as caught:
        for _ in range(3):
            bus.ping(1)
    assert not isinstance(caught.value, (DriverTimeout, ChecksumError))


def test_closed_bus_refuses(bus: DynamixelBus) -> None:
    bus.close()
    bus.close()
    with pytest.raises(DriverError, match="closed"):
        bus.ping(1)


def test_servo_reported_crc_error_is_retried(
    bus: DynamixelBus, servo_emulator: ServoBusEmulator
) -> None:
    servo_emulator.corrupt_requests(1)
    assert bus.read(5, ct.PRESENT_POSITION.address, 4) == le(2048, 4)
    assert bus.stats.retries == 1
    servo_emulator.corrupt_requests(3)
    with pytest.raises(ChecksumError, match="reported a CRC error"):
        bus.ping(5)
