"""Finger geometry of the gripper: opening width <-> servo position.

The servo turns a pinion of radius ``pinion_radius_m`` between two racks, one per finger,
so the fingers slide symmetrically and the opening grows by twice the arc the pinion
turns: ``width = min_width_m + 2 * pinion_radius_m * direction * (ticks - closed_ticks) *
2π / 4096``. Two racks push back on the pinion, so a squeeze of F newtons on the book
needs a torque of ``2 F r`` at the servo.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bookbot_bt.drivers.dynamixel.control_table import TICKS_PER_TURN

RAD_PER_TICK = 2.0 * math.pi / TICKS_PER_TURN


@dataclass(frozen=True)
class FingerGeometry:
    """The mapping between finger opening (m) and servo ticks, and force to current."""

    pinion_radius_m: float
    min_width_m: float
    max_width_m: float
    closed_ticks: int = 2048
    direction: int = 1
    torque_constant_nm_per_a: float = 1.8

    def width_m(self, ticks: int) -> float:
        """Opening between the fingers for a servo position."""
        angle = self.direction * (ticks - self.closed_ticks) * RAD_PER_TICK
        return self.min_width_m + 2.0 * self.pinion_radius_m * angle

    def ticks(self, width_m: float) -> int:
        """Servo position for an opening."""
        angle = (width_m - self.min_width_m) / (2.0 * self.pinion_radius_m)
        return self.closed_ticks + self.direction * round(angle / RAD_PER_TICK)

    def current_ma(self, force_n: float) -> float:
        """Motor current in mA that squeezes with ``force_n`` newtons."""
        torque_nm = 2.0 * force_n * self.pinion_radius_m
        return 1000.0 * torque_nm / self.torque_constant_nm_per_a

    def force_n(self, current_ma: float) -> float:
        """Squeeze in newtons for a motor current in mA."""
        torque_nm = self.torque_constant_nm_per_a * current_ma / 1000.0
        return torque_nm / (2.0 * self.pinion_radius_m)
