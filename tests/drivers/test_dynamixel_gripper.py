"""DynamixelGripper through the X-series emulator: widths, gentle grasp, holding."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
from bookbot_bt.drivers.errors import DriverError, HardwareFault, LimitError
from bookbot_bt.drivers.gripper import DynamixelGripper
from bookbot_bt.drivers.gripper_geometry import FingerGeometry
from bookbot_bt.drivers.interfaces import GoalState
from bookbot_bt.errors import ConfigError

PARAMS = {"id": 7, "pinion_radius_m": 0.012, "max_width_m": 0.08, "closed_ticks": 1024}


@pytest.fixture
def gripper(bus: DynamixelBus, sim_clock: SimClock) -> Iterator[DynamixelGripper]:
    gripper = DynamixelGripper.from_params(bus, PARAMS, source="robot.yaml", clock=sim_clock)
    yield gripper
    gripper.close()


def settle(gripper: DynamixelGripper, clock: SimClock, end_s: float = 10.0) -> GoalState:
    while gripper.status().running and clock.now() < end_s:
        clock.advance(0.05)
    return gripper.status().state


def test_geometry_round_trips_and_force_matches_current() -> None:
    geometry = FingerGeometry(0.012, 0.0, 0.08, closed_ticks=1000, direction=-1)
    for width in (0.0, 0.01, 0.0333, 0.08):
        assert abs(geometry.width_m(geometry.ticks(width)) - width) < 2 * 0.012 * 0.0016
    assert geometry.ticks(0.02) < 1000
    assert geometry.force_n(geometry.current_ma(12.5)) == pytest.approx(12.5)


def test_setup_selects_current_based_position_mode(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator
) -> None:
    servo = servo_emulator.servos[7]
    assert servo.get(ct.OPERATING_MODE) == ct.MODE_CURRENT_BASED_POSITION
    assert servo.torque


def test_open_to_a_width(gripper: DynamixelGripper, sim_clock: SimClock) -> None:
    gripper.open_to(0.05)
    assert settle(gripper, sim_clock) is GoalState.DONE
    assert gripper.width() == pytest.approx(0.05, abs=0.001)
    assert not gripper.holding()


def test_grasp_stops_on_contact_and_holds(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    gripper.open_to(0.06)
    settle(gripper, sim_clock)
    book_ticks = gripper.geometry.ticks(0.03)
    servo_emulator.servos[7].place_obstacle(book_ticks)  # a 30 mm book between the fingers
    gripper.grasp(force_n=8.0)
    assert settle(gripper, sim_clock) is GoalState.DONE
    assert gripper.holding()
    assert gripper.width() == pytest.approx(0.03, abs=0.001)
    goal_current = servo_emulator.servos[7].get(ct.GOAL_CURRENT) * ct.CURRENT_UNIT_MA
    assert goal_current == pytest.approx(gripper.geometry.current_ma(8.0), abs=ct.CURRENT_UNIT_MA)


def test_grasp_on_nothing_closes_and_does_not_hold(
    gripper: DynamixelGripper, sim_clock: SimClock
) -> None:
    gripper.open_to(0.04)
    settle(gripper, sim_clock)
    gripper.grasp()
    assert settle(gripper, sim_clock) is GoalState.DONE
    assert gripper.width() == pytest.approx(0.0, abs=0.001)
    assert not gripper.holding()


def test_limits_are_checked_before_sending(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator
) -> None:
    before = servo_emulator.received
    with pytest.raises(LimitError):
        gripper.open_to(0.09)
    with pytest.raises(LimitError):
        gripper.grasp(force_n=500.0)
    assert servo_emulator.received == before


def test_overload_raises_hardware_fault(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    gripper.open_to(0.05)
    servo_emulator.overload(7)
    sim_clock.advance(0.1)
    with pytest.raises(HardwareFault) as caught:
        gripper.status()
    assert caught.value.device_id == 7 and caught.value.error_bits == 0x20
    assert gripper.status().state is GoalState.IDLE


def test_bad_config_names_the_key(bus: DynamixelBus) -> None:
    with pytest.raises(ConfigError) as caught:
        DynamixelGripper.from_params(bus, {**PARAMS, "max_width_m": -1.0}, source="r.yaml")
    assert caught.value.key == "devices.gripper.max_width_m"
    with pytest.raises(ConfigError) as caught:
        DynamixelGripper.from_params(bus, {"closed_ticks": 1024})
    assert caught.value.key == "devices.gripper.id"


def test_vanished_port_raises_driver_error(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    gripper.open_to(0.05)
    servo_emulator.vanish()
    sim_clock.advance(0.1)
    with pytest.raises(DriverError):
        gripper.status()
    assert gripper.status().state is GoalState.IDLE  # cancelled on the way out
