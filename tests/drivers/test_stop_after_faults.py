"""A stop after a reply fault never drives a joint: no joint moves more than 1 deg after it.

The arm, the gripper and the base are stopped on the emulators with faults injected while
they move; the emulated servos then run on for seconds of clock time, and each joint must
be within 1 deg of where it was when stop() returned.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.arm import DynamixelArm
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.emulators.faults import Fault
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.gripper import DynamixelGripper
from bookbot_bt.drivers.interfaces import GoalState

ONE_DEG_RAD = math.radians(1.0)
JOINTS = {
    f"j{i}": {"id": i, "min_rad": -2.0, "max_rad": 2.0, "max_velocity_radps": 2.0}
    for i in range(1, 7)
}
JOINTS["j2"] = {**JOINTS["j2"], "direction": -1, "gear_ratio": 1.5, "zero_ticks": 2000}


@pytest.fixture
def arm(bus: DynamixelBus, sim_clock: SimClock) -> Iterator[DynamixelArm]:
    arm = DynamixelArm.from_params(bus, {"joints": JOINTS}, source="robot.yaml", clock=sim_clock)
    yield arm
    arm.close()


def present_rad(arm: DynamixelArm, emulator: ServoBusEmulator) -> np.ndarray:
    """Each joint's true angle, straight from the emulated servos (no bus involved)."""
    emulator.advance()
    return np.array(
        [j.to_rad(emulator.servos[j.servo_id].get(ct.PRESENT_POSITION)) for j in arm.joints]
    )


def torques(emulator: ServoBusEmulator) -> dict[int, bool]:
    """Whether each servo has torque on, once it obeyed every instruction sent so far."""
    emulator.settle()
    return {i: servo.torque for i, servo in emulator.servos.items() if i <= 6}


def moving_far(arm: DynamixelArm, clock: SimClock) -> None:
    """A long move, polled once at its start, then left running for 0.4 s unread."""
    arm.move_to([1.5, -1.5, 1.5, -1.5, 1.5, -1.5])
    clock.advance(0.1)
    assert arm.status().running  # the last positions the driver read: 0.1 s in
    clock.advance(0.4)  # the joints move on; the driver has not looked


def assert_still(arm: DynamixelArm, emulator: ServoBusEmulator, clock: SimClock) -> None:
    at_stop = present_rad(arm, emulator)
    clock.advance(3.0)
    drift = np.abs(present_rad(arm, emulator) - at_stop)
    assert float(drift.max()) <= ONE_DEG_RAD, f"moved {np.degrees(drift).round(2)} deg"


@pytest.mark.parametrize("fault", [Fault.NO_REPLY, Fault.CORRUPT_CRC])
def test_persistent_reply_faults_mid_move_leave_every_joint_still(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock, fault: Fault
) -> None:
    moving_far(arm, sim_clock)
    servo_emulator.faults.inject(fault, 10_000)
    with pytest.raises(DriverError):
        arm.status()  # the poll fails; the driver stops the arm before raising
    assert arm.status().state is GoalState.IDLE
    assert_still(arm, servo_emulator, sim_clock)
    assert not any(torques(servo_emulator).values())  # stopped limp
    with pytest.raises(DriverError, match=r"j1, j2, j3, j4, j5, j6 did not answer"):
        arm.stop()  # a stop says what it could not do
    servo_emulator.faults.clear()
    arm.stop()  # the bus is back: a stop holds, torque stays off until the next goal
    assert not any(torques(servo_emulator).values())
    arm.move_to([0.0] * 6)
    assert all(torques(servo_emulator).values())


def test_a_transient_fault_holds_at_a_fresh_reading(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    moving_far(arm, sim_clock)
    servo_emulator.faults.inject(Fault.NO_REPLY, 18)  # 3 sync reads of 6: the poll fails
    with pytest.raises(DriverError):
        arm.status()
    assert all(torques(servo_emulator).values())  # held, not limp
    assert_still(arm, servo_emulator, sim_clock)
    arm.move_to([0.0] * 6)  # the arm goes on working after the fault
    assert arm.status().running


def test_one_silent_servo_goes_limp_and_the_others_hold(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    moving_far(arm, sim_clock)
    servo_emulator.mute(3)
    with pytest.raises(DriverError, match="j3 did not answer"):
        arm.stop()
    assert torques(servo_emulator) == {1: True, 2: True, 3: False, 4: True, 5: True, 6: True}
    assert_still(arm, servo_emulator, sim_clock)
    servo_emulator.mute(3, muted=False)
    arm.move_to([0.0] * 6)  # torque comes back on j3, holding where it was first
    assert torques(servo_emulator)[3]


def test_stop_on_a_healthy_bus_holds_where_the_joints_are(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    moving_far(arm, sim_clock)
    arm.stop()
    assert_still(arm, servo_emulator, sim_clock)
    assert np.allclose(arm.joint_positions(), present_rad(arm, servo_emulator), atol=0.005)


@pytest.fixture
def gripper(bus: DynamixelBus, sim_clock: SimClock) -> Iterator[DynamixelGripper]:
    gripper = DynamixelGripper.from_params(
        bus, {"id": 7, "closed_ticks": 1024}, source="robot.yaml", clock=sim_clock
    )
    yield gripper
    gripper.close()


def finger_ticks(emulator: ServoBusEmulator) -> int:
    emulator.advance()
    return emulator.servos[7].get(ct.PRESENT_POSITION)


def test_gripper_stop_under_faults_never_moves_the_fingers_back(
    gripper: DynamixelGripper, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    gripper.open_to(0.08)
    sim_clock.advance(0.02)
    assert gripper.status().running
    sim_clock.advance(0.1)  # the fingers open on, unread
    servo_emulator.faults.inject(Fault.NO_REPLY, 10_000)
    with pytest.raises(DriverError, match="torque switched off"):
        gripper.stop()
    at_stop = finger_ticks(servo_emulator)
    sim_clock.advance(3.0)
    assert abs(finger_ticks(servo_emulator) - at_stop) <= 4096 / 360
    servo_emulator.faults.clear()
    gripper.open_to(0.05)  # torque back on for the next goal
    servo_emulator.settle()
    assert servo_emulator.servos[7].torque
