"""The physics world's base: the geometric world's base with a bounded angular acceleration.

`drivers.sim.base.SimBase` starts a turn on the spot at its full turn rate at once. With
the book held only by the pads' friction, a hand a metre from the axis jumping to 0.6 m/s
throws the book out of the grip (into the hand's own body), so here a turn speeds up at
most at `TURN_ACCEL_RADPS2`, the same rate at which the base already slows its turns.
Everything else (the lines, the odometry errors, the fixes) is the geometric base's.
"""

from __future__ import annotations

import math

from drivers.sim.base import SimBase

#: The largest change of the turn rate, rad/s^2 (SimBase slows its turns at this rate).
TURN_ACCEL_RADPS2 = 2.0


class PhysicsBase(SimBase):
    """A `SimBase` whose turns on the spot start smoothly."""

    def _turn_toward(self, error: float, dt_s: float) -> float:
        rate = super()._turn_toward(error, dt_s)
        reachable = abs(self._turning) + TURN_ACCEL_RADPS2 * dt_s
        return math.copysign(min(abs(rate), reachable), rate)
