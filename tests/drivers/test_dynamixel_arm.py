"""DynamixelArm through the X-series emulator on a pseudo-terminal, on simulated time."""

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
from bookbot_bt.drivers.errors import DriverError, HardwareFault, LimitError
from bookbot_bt.drivers.interfaces import GoalState, JointTrajectory
from bookbot_bt.drivers.joints import JointSpec
from bookbot_bt.errors import ConfigError

JOINTS = {
    f"j{i}": {"id": i, "min_rad": -2.0, "max_rad": 2.0, "max_velocity_radps": 2.0}
    for i in range(1, 7)
}
JOINTS["j2"] = {**JOINTS["j2"], "direction": -1, "gear_ratio": 1.5, "zero_ticks": 2000}


@pytest.fixture
def arm(bus: DynamixelBus, sim_clock: SimClock) -> Iterator[DynamixelArm]:
    arm = DynamixelArm.from_params(
        bus, {"joints": JOINTS, "settle_timeout_s": 0.5}, source="robot.yaml", clock=sim_clock
    )
    yield arm
    arm.close()


def run(arm: DynamixelArm, clock: SimClock, *, dt_s: float = 0.05, end_s: float = 10) -> GoalState:
    state = arm.status().state
    while state is GoalState.RUNNING and clock.now() < end_s:
        clock.advance(dt_s)
        state = arm.status().state
    return state


def test_joint_mapping_round_trips() -> None:
    joint = JointSpec("j", 1, -2.0, 2.0, direction=-1, zero_ticks=2000, gear_ratio=1.5)
    for q in np.linspace(-1.0, 1.0, 11):
        assert abs(joint.to_rad(joint.to_ticks(float(q))) - q) < 2 * math.pi / 4096
    assert joint.to_ticks(0.0) == 2000
    assert joint.to_ticks(0.1) < 2000  # direction -1


def test_move_reaches_the_goal_and_reports_done(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    goal = [0.3, -0.4, 0.5, 0.0, -0.2, 0.1]
    arm.move_to(goal)
    assert arm.status().running
    assert run(arm, sim_clock) is GoalState.DONE
    assert np.allclose(arm.joint_positions(), goal, atol=0.01)
    assert not arm.joint_positions().flags.writeable
    # j2 turns the other way through a 1.5 gear from 2000 ticks
    expected = 2000 - round(-0.4 * 1.5 * 4096 / (2 * math.pi))
    assert abs(servo_emulator.servos[2].get(ct.PRESENT_POSITION) - expected) <= 10


def test_goal_outside_the_limits_sends_nothing(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator
) -> None:
    before = servo_emulator.received
    with pytest.raises(LimitError) as caught:
        arm.move_to([0.0, 0.0, 2.5, 0.0, 0.0, 0.0])
    assert caught.value.joint == "j3"
    with pytest.raises(LimitError):
        arm.move_to([0.0] * 5)
    assert servo_emulator.received == before


def test_too_short_a_duration_is_a_limit_error(arm: DynamixelArm) -> None:
    with pytest.raises(LimitError, match="rad/s"):
        arm.move_to([1.5, 0, 0, 0, 0, 0], duration_s=0.1)


def test_blocked_joint_fails_after_the_timeout(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    servo_emulator.servos[5].place_obstacle(2048 + 200)
    arm.move_to([0, 0, 0, 0, 1.0, 0])
    assert run(arm, sim_clock) is GoalState.FAILED
    assert "j5" in arm.status().reason and "timed out" in arm.status().reason
    assert sim_clock.now() < 2.0  # about 0.5 s of motion plus the 0.5 s settle time-out


def test_follow_streams_the_trajectory(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    times = np.linspace(0.0, 1.0, 11)
    ramp = 0.5 * times
    positions = np.column_stack([ramp, -ramp, ramp, 0 * ramp, ramp, -ramp])
    names = ("j6", "j5", "j4", "j3", "j2", "j1")  # any order: the driver reorders
    arm.follow(JointTrajectory(names, times, positions[:, ::-1]))
    seen = []
    while arm.status().running and sim_clock.now() < 5.0:
        sim_clock.advance(0.05)
        seen.append(servo_emulator.servos[1].get(ct.GOAL_POSITION))
    assert arm.status().done
    assert len(set(seen)) > 5  # set-points went out along the way, not one jump
    assert np.allclose(arm.joint_positions(), positions[-1], atol=0.01)


def test_too_fast_a_trajectory_is_refused(arm: DynamixelArm) -> None:
    names = tuple(f"j{i}" for i in range(1, 7))
    fast = np.zeros((2, 6))
    fast[1, 3] = 1.0
    with pytest.raises(LimitError, match="j4"):
        arm.follow(JointTrajectory(names, np.array([0.0, 0.1]), fast))


def test_overload_raises_hardware_fault_and_holds_the_others(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    arm.move_to([0.5, 0, 0, 0, 0, 0])
    sim_clock.advance(0.1)
    arm.status()
    servo_emulator.overload(3)
    sim_clock.advance(0.1)
    with pytest.raises(HardwareFault) as caught:
        arm.status()
    assert caught.value.device_id == 3 and caught.value.error_bits == 0x20
    assert "overload" in str(caught.value)
    assert arm.status().state is GoalState.IDLE  # the goal was cancelled
    arm.bus.ping(1)  # a reply: the hold written before it has been served
    held = servo_emulator.servos[1].get(ct.GOAL_POSITION)
    assert held < 2048 + round(0.5 * 4096 / (2 * math.pi))  # stopped short of the goal


def test_garbage_and_lost_replies_are_survived(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    arm.move_to([0.2] * 6)
    servo_emulator.faults.inject(Fault.EXTRA_BYTES, 3)
    servo_emulator.faults.inject(Fault.CORRUPT_CRC, 1)
    servo_emulator.faults.inject(Fault.LOSE_BYTES, 1)
    assert run(arm, sim_clock) is GoalState.DONE


def test_port_vanishing_mid_motion_raises(
    arm: DynamixelArm, servo_emulator: ServoBusEmulator, sim_clock: SimClock
) -> None:
    arm.move_to([0.5] * 6)
    sim_clock.advance(0.1)
    arm.status()
    servo_emulator.vanish()
    with pytest.raises(DriverError):
        for _ in range(3):
            sim_clock.advance(0.1)
            arm.status()


def test_config_errors_name_the_key(bus: DynamixelBus, sim_clock: SimClock) -> None:
    bad = {**JOINTS, "j3": {**JOINTS["j3"], "id": "three"}}
    with pytest.raises(ConfigError) as caught:
        DynamixelArm.from_params(bus, {"joints": bad}, source="robot.yaml", clock=sim_clock)
    assert caught.value.key == "devices.arm.joints.j3.id"
    twice = {**JOINTS, "j3": {**JOINTS["j3"], "id": 1}}
    with pytest.raises(ConfigError, match="j1"):
        DynamixelArm.from_params(bus, {"joints": twice}, clock=sim_clock)
    with pytest.raises(ConfigError) as caught:
        DynamixelArm.from_params(bus, {"joints": JOINTS, "speed": 1}, clock=sim_clock)
    assert caught.value.key == "devices.arm.speed"
