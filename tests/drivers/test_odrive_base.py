"""ODriveBase through the two-axis ODrive emulator on a pseudo-terminal, simulated time."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.emulators.faults import Fault
from bookbot_bt.drivers.emulators.odrive import ODriveEmulator
from bookbot_bt.drivers.errors import DriverError, HardwareFault, LimitError
from bookbot_bt.drivers.interfaces import GoalState, Pose2D
from bookbot_bt.drivers.odrive import protocol as od
from bookbot_bt.drivers.odrive.base import ODriveBase
from bookbot_bt.errors import ConfigError

PARAMS = {"wheel_radius_m": 0.075, "track_m": 0.4, "timeout_s": 0.2, "poll_period_s": 0.0}


@pytest.fixture
def odrive(sim_clock: SimClock) -> Iterator[ODriveEmulator]:
    emulator = ODriveEmulator(clock=sim_clock).start()
    yield emulator
    emulator.stop()


@pytest.fixture
def base(odrive: ODriveEmulator, sim_clock: SimClock) -> Iterator[ODriveBase]:
    base = ODriveBase.from_params(odrive.port_path, PARAMS, source="robot.yaml", clock=sim_clock)
    yield base
    base.close()


def drive(base: ODriveBase, clock: SimClock, end_s: float = 60.0) -> list[float]:
    speeds = []
    while base.status().running and clock.now() < end_s:
        clock.advance(0.02)
        speeds.append(abs(base.velocity()[0]))
    return speeds


def test_checksum_lines_round_trip() -> None:
    line = od.encode("r axis0.error", with_checksum=True)
    assert line.startswith(b"r axis0.error *") and line.endswith(b"\n")
    text, value = od.split_checksum(line.strip())
    assert value == od.checksum(text)
    with pytest.raises(od.BadChecksum):
        od.decode(b"0.5 1.0 *3", with_checksum=True)
    assert od.parse_feedback("1.25 -0.5") == (1.25, -0.5)
    reply = b"0.5 1.0*" + str(od.checksum(b"0.5 1.0")).encode()  # as the firmware answers
    assert od.decode(reply, with_checksum=True) == "0.5 1.0"


def test_setup_enters_closed_loop_velocity_control_with_watchdog(
    base: ODriveBase, odrive: ODriveEmulator
) -> None:
    for axis in odrive.model.axes:
        assert axis.props["current_state"] == od.AXIS_STATE_CLOSED_LOOP_CONTROL
        assert axis.props["controller.config.control_mode"] == od.CONTROL_MODE_VELOCITY_CONTROL
        assert axis.props["config.enable_watchdog"] == 1
    assert any(command.startswith("u 0") for command in odrive.model.commands)


def test_drives_to_a_goal_pose_within_tolerance_at_most_0_3_mps(
    base: ODriveBase, sim_clock: SimClock
) -> None:
    goal = Pose2D(1.0, 0.5, math.pi / 2)
    base.move_to(goal, speed_mps=0.3, tolerance_m=0.01)
    speeds = drive(base, sim_clock)
    assert base.status().state is GoalState.DONE
    pose = base.odometry()
    assert pose.distance_to(goal) <= 0.011
    assert abs(pose.yaw - goal.yaw) <= 0.03
    assert max(speeds) <= 0.3 + 0.01
    assert max(speeds) > 0.25  # it did cruise near the line-following speed
    sim_clock.advance(0.5)
    assert abs(base.velocity()[0]) < 1e-3  # stopped


def test_follows_a_path_through_waypoints(base: ODriveBase, sim_clock: SimClock) -> None:
    path = [Pose2D(0.5, 0.0, 0.0), Pose2D(0.5, 0.5, 0.0)]
    base.follow_path(path, speed_mps=0.2, tolerance_m=0.02)
    passed_corner = False
    while base.status().running and sim_clock.now() < 60:
        sim_clock.advance(0.02)
        pose = base.odometry()
        passed_corner |= pose.distance_to(path[0]) < 0.05
    assert base.status().done and passed_corner
    assert base.odometry().distance_to(path[1]) <= 0.021


def test_speed_above_the_limit_is_refused(base: ODriveBase) -> None:
    with pytest.raises(LimitError):
        base.move_to(Pose2D(1, 0, 0), speed_mps=0.5)


def test_motor_error_raises_hardware_fault_and_stops(
    base: ODriveBase, odrive: ODriveEmulator, sim_clock: SimClock
) -> None:
    base.move_to(Pose2D(2.0, 0.0, 0.0))
    sim_clock.advance(0.5)
    base.status()
    odrive.inject_error(1, 0x40)
    with pytest.raises(HardwareFault) as caught:
        base.status()
    assert caught.value.device_id == 1 and caught.value.error_bits == 0x40
    assert base.status().state is GoalState.IDLE
    base.client.read_number("vbus_voltage")  # a reply: the stop before it was served
    assert odrive.model.axes[0].props["controller.input_vel"] == 0.0


def test_unfed_watchdog_is_cleared_before_the_next_goal(
    base: ODriveBase, odrive: ODriveEmulator, sim_clock: SimClock
) -> None:
    sim_clock.advance(2.0)  # nobody polls: the watchdog trips both axes
    base.odometry()
    assert odrive.model.axes[0].props["current_state"] == od.AXIS_STATE_IDLE
    base.move_to(Pose2D(0.2, 0.0, 0.0))
    assert drive(base, sim_clock) and base.status().done


def test_faulty_replies_are_retried(
    base: ODriveBase, odrive: ODriveEmulator, sim_clock: SimClock
) -> None:
    base.move_to(Pose2D(0.3, 0.0, 0.0))
    for fault in (Fault.CORRUPT_CRC, Fault.EXTRA_BYTES, Fault.NO_REPLY, Fault.LOSE_BYTES):
        odrive.faults.inject(fault)
        sim_clock.advance(0.02)
        base.status()
    drive(base, sim_clock)
    assert base.status().done
    assert base.client.retried == 4


def test_port_vanishing_raises(
    base: ODriveBase, odrive: ODriveEmulator, sim_clock: SimClock
) -> None:
    base.move_to(Pose2D(1.0, 0.0, 0.0))
    sim_clock.advance(0.1)
    base.status()
    odrive.vanish()
    with pytest.raises(DriverError):
        for _ in range(3):
            sim_clock.advance(0.1)
            base.status()


def test_missing_geometry_names_the_key(odrive: ODriveEmulator) -> None:
    with pytest.raises(ConfigError) as caught:
        ODriveBase.from_params(odrive.port_path, {"wheel_radius_m": 0.05}, source="robot.yaml")
    assert caught.value.key == "devices.base.track_m"
