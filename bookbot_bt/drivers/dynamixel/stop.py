"""Stopping servos safely when the bus may be failing (docs/drivers.md, Stop policy).

A stop must never command a joint toward where it *was*: a goal built from positions read
before a fault can lie far behind a joint that kept moving, and writing it drives the
joint backward. `stop_servos` therefore holds each servo at a present position read *now*:

1. one sync read of Present Position (132) for every id, tried ``attempts`` times (each
   with the bus's own retries);
2. when that fails, each id on its own, one transaction without bus retries (a single
   dead servo must not cost the others their hold);
3. every id that answered gets Goal Position (116) = the ticks it just reported, in one
   sync write (the raw ticks, so no conversion can shift it);
4. every id that did not answer is stopped by the servo itself: Torque Enable (64) = 0 in
   a sync write, which needs no reply. The motor stops driving at once and the joint is no
   longer commanded anywhere. (Profile Velocity (112) = 0 is *not* a stop on X-series
   servos: 0 means "no velocity limit".)

`StopOutcome.limp` lists the servos left without torque; the driver reports them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.bus import DynamixelBus
from bookbot_bt.drivers.dynamixel.packet import le
from bookbot_bt.drivers.errors import DriverError

#: Sync reads of the present position a stop tries before reading each servo alone.
STOP_READ_ATTEMPTS = 2


@dataclass(frozen=True)
class StopOutcome:
    """How a stop went: the ticks each answering servo now holds, the ids left limp."""

    held_ticks: dict[int, int]
    limp: tuple[int, ...]

    @property
    def complete(self) -> bool:
        """Whether every servo holds a fresh present position (none went limp)."""
        return not self.limp


def read_present_ticks(
    bus: DynamixelBus, ids: Sequence[int], *, attempts: int = STOP_READ_ATTEMPTS
) -> dict[int, int]:
    """Present Position of each id that answers now (ids that do not are left out)."""
    address, size = ct.PRESENT_POSITION.address, ct.PRESENT_POSITION.size
    for _ in range(max(attempts, 1)):
        try:
            replies = bus.sync_read(ids, address, size)
        except DriverError:
            continue
        return {i: int.from_bytes(replies[i], "little", signed=True) for i in ids}
    present: dict[int, int] = {}
    for device_id in ids:
        try:
            raw = bus.read(device_id, address, size, retries=0)
        except DriverError:
            continue
        present[device_id] = int.from_bytes(raw, "little", signed=True)
    return present


def stop_servos(
    bus: DynamixelBus, ids: Sequence[int], *, attempts: int = STOP_READ_ATTEMPTS
) -> StopOutcome:
    """Hold every servo of ``ids`` where it is now; torque off those that cannot be read.

    Raises:
        DriverError: only when the port itself is gone (nothing can reach the servos).
    """
    present = read_present_ticks(bus, ids, attempts=attempts)
    limp = tuple(device_id for device_id in ids if device_id not in present)
    if limp:  # first: the servos we cannot see stop driving at once
        bus.sync_write(ct.TORQUE_ENABLE.address, {device_id: b"\x00" for device_id in limp})
    if present:
        bus.sync_write(ct.GOAL_POSITION.address, {i: le(t, 4) for i, t in present.items()})
    return StopOutcome(held_ticks=present, limp=limp)
