"""Ports from URLs: serial://, pyserial's loop://, emulator://NAME; streaming arm thread."""

from __future__ import annotations

import time

import numpy as np
import pytest

from bookbot_bt.clock import WallClock
from bookbot_bt.drivers.arm import DynamixelArm
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.emulators.registry import register, start_servo_bus, unregister
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
from bookbot_bt.drivers.errors import DriverError, DriverTimeout
from bookbot_bt.drivers.interfaces import JointTrajectory
from bookbot_bt.drivers.joints import JointSpec
from bookbot_bt.drivers.ports import emulator_name, open_port, split_serial_url


def test_serial_urls_give_path_and_baud() -> None:
    assert split_serial_url("serial:///dev/ttyUSB0?baud=57600", 1_000_000) == (
        "/dev/ttyUSB0",
        57600,
    )
    assert split_serial_url("serial:///dev/ttyACM1", 115200) == ("/dev/ttyACM1", 115200)
    assert split_serial_url("loop://", 9600) == ("loop://", 9600)
    assert emulator_name("emulator://dynamixel") == "dynamixel"
    assert emulator_name("loop://") is None


def test_missing_port_and_unknown_emulator_are_driver_errors() -> None:
    with pytest.raises(DriverError, match="cannot open"):
        open_port("serial:///dev/does-not-exist", baudrate=9600, timeout_s=0.01, device="arm")
    with pytest.raises(DriverError, match="no emulator named 'nobody'"):
        open_port("emulator://nobody", baudrate=9600, timeout_s=0.01)


def test_a_loop_port_echo_is_not_taken_for_a_reply() -> None:
    bus = DynamixelBus("loop://", timeout_s=0.01, retries=1)
    with pytest.raises(DriverTimeout):
        bus.ping(1)  # the echoed instruction packet is no status packet
    bus.close()


def test_emulator_urls_reach_the_registered_emulator() -> None:
    emulator = ServoBusEmulator([9]).start()
    register("bench-bus", emulator)
    try:
        bus = DynamixelBus("emulator://bench-bus", timeout_s=0.1)
        assert bus.ping(9) == 1020
        bus.close()
    finally:
        unregister("bench-bus")
        emulator.stop()


def test_streaming_thread_follows_a_trajectory_in_wall_time() -> None:
    emulator = start_servo_bus("stream-bus", [1, 2])
    joints = [JointSpec(f"j{i}", i, -1.0, 1.0, max_velocity_radps=3.0) for i in (1, 2)]
    bus = DynamixelBus("emulator://stream-bus", timeout_s=0.1)
    arm = DynamixelArm(bus, joints, clock=WallClock(), stream_hz=200.0, settle_timeout_s=1.0)
    try:
        times = np.array([0.0, 0.1, 0.2])
        arm.follow(
            JointTrajectory(("j1", "j2"), times, np.array([[0, 0], [0.1, -0.1], [0.2, -0.2]]))
        )
        deadline = time.monotonic() + 5.0
        while arm.status().running and time.monotonic() < deadline:
            time.sleep(0.01)
        assert arm.status().done
        assert np.allclose(arm.joint_positions(), [0.2, -0.2], atol=0.01)
        assert arm.cycles > 5  # the thread ran the cycle, not the polls
    finally:
        arm.close()
        emulator.stop()


def test_socket_urls_reach_a_servo_bus_over_tcp() -> None:
    import socket
    import threading

    from bookbot_bt.drivers.dynamixel import packet as pk
    from bookbot_bt.drivers.dynamixel.reader import PacketReader
    from bookbot_bt.drivers.emulators.servo_bus import ServoBusModel

    model = ServoBusModel([3])
    server = socket.create_server(("127.0.0.1", 0))
    server.settimeout(2.0)
    port = server.getsockname()[1]

    def serve() -> None:
        connection, _ = server.accept()
        connection.settimeout(2.0)
        reader = PacketReader()
        with connection:
            while True:
                try:
                    data = connection.recv(4096)
                except OSError:
                    return
                if not data:
                    return
                for item in reader.feed(data):
                    if isinstance(item, pk.Packet):
                        for reply in model.answer(item):
                            connection.sendall(reply)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    bus = DynamixelBus(f"socket://127.0.0.1:{port}", timeout_s=0.2)
    try:
        assert bus.ping_info(3) == (1020, 46)
    finally:
        bus.close()
        thread.join(timeout=2.0)
        server.close()
