"""`bookbot bench drivers`: the Dynamixel figures, measured through the emulator on a pty.

- sync read round trip: one sync read of present position from 7 servos (request out, 7
  status packets back) through the X-series emulator on a pseudo-terminal: median, p95.
- arm control rate: `DynamixelArm.update()` (sync read of 6 joints + sync write of the
  streamed set-point) back to back while following a trajectory; target >= 200 Hz.
Both twice: on the bare pseudo-terminal (bytes move at once) and with the emulator spending
each byte's time on a 1 Mbaud wire (10 bits a byte; servo return delay 0).
- codec throughput: encoding and decoding status packets (packets/s, MB/s) and framing a
  stream of them with the `PacketReader`.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

CONTROL_TARGET_HZ = 200.0
#: The servo bus's rate; the "at 1 Mbaud" figures make the emulator spend each byte's wire time.
WIRE_BAUDRATE = 1_000_000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--samples", type=int, default=1000, help="sync reads to time")
    parser.add_argument("--seconds", type=float, default=2.0, help="control loop duration")
    parser.add_argument("--packets", type=int, default=20000, help="packets for the codec")


def run(args: argparse.Namespace) -> int:
    figures = {
        "sync_read_7": _sync_read(args.samples, None),
        "sync_read_7_at_1mbaud": _sync_read(args.samples, WIRE_BAUDRATE),
        "arm_control": _control_rate(args.seconds, None),
        "arm_control_at_1mbaud": _control_rate(args.seconds, WIRE_BAUDRATE),
        "codec": _codec(args.packets),
    }
    ok = True
    for key in ("arm_control", "arm_control_at_1mbaud"):
        meets = figures[key]["rate_hz"] >= CONTROL_TARGET_HZ
        figures[key]["target_hz"] = CONTROL_TARGET_HZ
        figures[key]["meets_target"] = meets
        ok = ok and meets
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        _print_table(figures)
    return 0 if ok else 1


def _percentile(values: list[float], fraction: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(fraction * (len(ordered) - 1)))]


def _sync_read(samples: int, wire_baudrate: int | None) -> dict[str, Any]:
    from bookbot_bt.drivers.dynamixel import control_table as ct
    from bookbot_bt.drivers.dynamixel import packet as pk
    from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
    from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator

    ids = [1, 2, 3, 4, 5, 6, 7]
    emulator = ServoBusEmulator(ids, wire_baudrate=wire_baudrate).start()
    bus = DynamixelBus(emulator.port_path, timeout_s=0.05)
    try:
        for _ in range(20):  # warm up
            bus.sync_read(ids, ct.PRESENT_POSITION.address, 4)
        times_ms = []
        for _ in range(samples):
            start = time.perf_counter()
            bus.sync_read(ids, ct.PRESENT_POSITION.address, 4)
            times_ms.append((time.perf_counter() - start) * 1000.0)
        retries = bus.stats.retries
    finally:
        bus.close()
        emulator.stop()
    request = len(pk.sync_read(ids, ct.PRESENT_POSITION.address, 4))
    replies = len(ids) * len(pk.encode_status(1, 0, bytes(4)))
    return {
        "servos": len(ids),
        "samples": samples,
        "bytes_on_the_wire": request + replies,
        "wire_time_at_1mbaud_ms": round((request + replies) * 10 / 1_000_000 * 1000.0, 3),
        "median_ms": round(statistics.median(times_ms), 4),
        "p95_ms": round(_percentile(times_ms, 0.95), 4),
        "max_ms": round(max(times_ms), 4),
        "retries": retries,
    }


def _control_rate(seconds: float, wire_baudrate: int | None) -> dict[str, Any]:
    import numpy as np

    from bookbot_bt.drivers.arm import DynamixelArm
    from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
    from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
    from bookbot_bt.drivers.interfaces import JointTrajectory
    from bookbot_bt.drivers.joints import JointSpec

    joints = [JointSpec(f"j{i}", i, -2.0, 2.0, max_velocity_radps=2.0) for i in range(1, 7)]
    emulator = ServoBusEmulator([1, 2, 3, 4, 5, 6, 7], wire_baudrate=wire_baudrate).start()
    bus = DynamixelBus(emulator.port_path, timeout_s=0.05)
    arm = DynamixelArm(bus, joints)
    try:
        times = np.linspace(0.0, seconds + 1.0, 50)
        wave = 0.5 * np.sin(times)[:, None] * np.ones((1, 6))
        arm.follow(JointTrajectory(tuple(j.name for j in joints), times, wave))
        cycles, gaps_ms = 0, []
        start = last = time.perf_counter()
        while last - start < seconds:
            arm.update()
            now = time.perf_counter()
            gaps_ms.append((now - last) * 1000.0)
            last = now
            cycles += 1
        elapsed = last - start
        retries = bus.stats.retries
    finally:
        arm.close()
        emulator.stop()
    return {
        "joints": len(joints),
        "cycles": cycles,
        "rate_hz": round(cycles / elapsed, 1),
        "cycle_p95_ms": round(_percentile(gaps_ms, 0.95), 4),
        "retries": retries,
    }


def _codec(packets: int) -> dict[str, Any]:
    from bookbot_bt.drivers.dynamixel import packet as pk
    from bookbot_bt.drivers.dynamixel.reader import PacketReader

    payload = bytes(range(8))
    start = time.perf_counter()
    encoded = [pk.encode_status(i % 7 + 1, 0, payload) for i in range(packets)]
    encode_s = time.perf_counter() - start
    start = time.perf_counter()
    for raw in encoded:
        pk.decode(raw)
    decode_s = time.perf_counter() - start
    stream = b"".join(encoded)
    reader = PacketReader()
    start = time.perf_counter()
    found = 0
    for offset in range(0, len(stream), 256):
        found += len(reader.feed(stream[offset : offset + 256]))
    frame_s = time.perf_counter() - start
    assert found == packets
    size_mb = len(stream) / 1e6
    return {
        "packets": packets,
        "packet_bytes": len(encoded[0]),
        "encode_packets_per_s": round(packets / encode_s),
        "decode_packets_per_s": round(packets / decode_s),
        "reader_packets_per_s": round(packets / frame_s),
        "reader_mb_per_s": round(size_mb / frame_s, 3),
    }


def _print_table(figures: dict[str, dict[str, Any]]) -> None:
    lines = ["Dynamixel drivers through the X-series emulator on a pseudo-terminal"]
    for key, wire in (("sync_read_7", "instant pty"), ("sync_read_7_at_1mbaud", "1 Mbaud wire")):
        sync = figures[key]
        lines.append(
            f"  sync read, {sync['servos']} servos, {wire} ({sync['samples']} samples): "
            f"median {sync['median_ms']:.3f} ms, p95 {sync['p95_ms']:.3f} ms, "
            f"max {sync['max_ms']:.3f} ms, retries {sync['retries']}"
        )
    for key, wire in (("arm_control", "instant pty"), ("arm_control_at_1mbaud", "1 Mbaud wire")):
        control = figures[key]
        verdict = "meets" if control["meets_target"] else "MISSES"
        lines.append(
            f"  arm control loop, {control['joints']} joints, {wire}: {control['rate_hz']:.0f} Hz,"
            f" p95 cycle {control['cycle_p95_ms']:.3f} ms ({verdict} {control['target_hz']:.0f} Hz)"
        )
    codec = figures["codec"]
    lines.append(
        f"  codec ({codec['packet_bytes']}-byte status packets): "
        f"encode {codec['encode_packets_per_s']:,}/s, decode {codec['decode_packets_per_s']:,}/s, "
        f"stream framing {codec['reader_packets_per_s']:,}/s ({codec['reader_mb_per_s']} MB/s)"
    )
    print("\n".join(lines))
