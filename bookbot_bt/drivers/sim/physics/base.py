"""The physics world's base: the geometric world's base with a bounded angular acceleration.

`drivers.sim.base.SimBase` changes its turn rate at once: a turn on the spot starts at the
full rate, and steering onto a line jumps between plus and minus that rate. With the book
held only by the pads' friction, a hand a metre from the axis jerked to 0.6 m/s throws
the book out of the grip (or into the hand's own body), so here the turn rate changes at
most at `TURN_ACCEL_RADPS2`, the rate at which the base already slows its turns on the
spot. Everything else (the lines, the odometry errors, the fixes) is the geometric base's.
"""

from __future__ import annotations

from bookbot_bt.drivers.sim.base import SimBase

#: The largest change of the turn rate, rad/s^2 (SimBase slows its turns at this rate).
TURN_ACCEL_RADPS2 = 2.0


class PhysicsBase(SimBase):
    """A `SimBase` whose turn rate changes smoothly."""

    def _move(self, v: float, w: float, dt_s: float) -> None:
        step = TURN_ACCEL_RADPS2 * dt_s
        w = min(max(w, self._turning - step), self._turning + step)
        super()._move(v, w, dt_s)
