"""The physics world's gripper: two finger slides on position servos with a force limit.

``open_to`` ramps both fingers' goal (half the opening each) at ``gripper_speed_mps`` with
the servos limited to `OPEN_FORCE_N`; ``grasp(force_n)`` ramps the goal to closed with the
servos limited to ``force_n`` (at most the gripper's `FINGER_FORCE_N`). Fingers that stop
short of their goal for `STOPPED_S` have met something: the goal is done and, when they
stopped on an object, they go on squeezing at the force limit (the goal jumps to closed).
``holding()`` is what the motor current tells: the fingers stand apart pressing with at
least half the grasp force (closing on nothing, the servos' lag needs about a tenth of
it). Nothing is attached: a held book stays between the fingers by the pads' friction.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import DONE, IDLE, RUNNING, GoalStatus, Gripper
from bookbot_bt.drivers.sim.physics.materials import FINGER_FORCE_N

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.physics.world import PhysicsWorld

#: Force limit of the servos while opening or moving to a width, N.
OPEN_FORCE_N = 10.0
#: Fingers this close to their goal have reached it, m.
REACHED_M = 0.0005
#: Fingers this far short of their goal and slower than STILL_MPS have stopped on something.
SHORT_M = 0.001
STILL_MPS = 0.002
STOPPED_S = 0.06
#: An opening narrower than this holds nothing, m.
EMPTY_M = 0.001


class PhysicsGripper(Gripper):
    """The gripper of the physics world, stepped by it."""

    def __init__(self, world: PhysicsWorld, max_opening_m: float, speed_mps: float) -> None:
        self.world = world
        self.max_opening_m = max_opening_m
        self.speed_mps = speed_mps
        self.goal_m = world.opening_m()  # the servos' goal (full opening)
        self.target_m = self.goal_m
        self.force_n = OPEN_FORCE_N
        self.squeezing = False
        self._moving = False
        self._stopped_s = 0.0
        self._status: GoalStatus = IDLE

    def open_to(self, width_m: float) -> None:
        if not 0.0 <= width_m <= self.max_opening_m + 1e-9:
            raise LimitError(
                f"opening {width_m * 1e3:.1f} mm outside [0, {self.max_opening_m * 1e3:.1f}] mm",
                device=self.name,
            )
        self._start(width_m, OPEN_FORCE_N)

    def grasp(self, *, force_n: float = 10.0) -> None:
        if force_n <= 0.0:
            raise LimitError("grasp force must be positive", device=self.name)
        if self.holding():
            self._status = DONE
            return
        self.world.mark("grasp")
        self.world.faults.on_close()
        self._start(0.0, min(force_n, FINGER_FORCE_N))

    def _start(self, width_m: float, force_n: float) -> None:
        self.goal_m = self.world.opening_m()
        self.target_m = width_m
        self.force_n = force_n
        self.squeezing = False
        self._moving = True
        self._stopped_s = 0.0
        self._status = RUNNING

    def width(self) -> float:
        return self.world.opening_m()

    def holding(self) -> bool:
        if self.width() < EMPTY_M:
            return False
        return self.world.squeeze_n() >= 0.5 * self.force_n

    def status(self) -> GoalStatus:
        return self._status

    def stop(self) -> None:
        """Stop ramping; the servos keep their goal (a squeeze goes on squeezing)."""
        self._moving = False
        if self._status.running:
            self._status = IDLE

    # --- simulation ------------------------------------------------------------------
    def command(self, dt_s: float) -> tuple[float, float]:
        """The servos' goal opening and force limit for the next step."""
        if self._moving and not self.squeezing:
            step = self.speed_mps * dt_s
            if self.target_m >= self.goal_m:
                self.goal_m = min(self.target_m, self.goal_m + step)
            else:
                self.goal_m = max(self.target_m, self.goal_m - step)
        return self.goal_m, self.force_n

    def observe(self, dt_s: float) -> None:
        """After a step: the goal reached, or the fingers stopped on something."""
        if not self._moving:
            return
        width = self.world.opening_m()
        ramped = abs(self.goal_m - self.target_m) < 1e-9
        if ramped and abs(width - self.target_m) < REACHED_M:
            self._finish()
            return
        short = abs(width - self.goal_m) > SHORT_M
        still = abs(self.world.opening_speed_mps()) < STILL_MPS
        self._stopped_s = self._stopped_s + dt_s if short and still else 0.0
        if self._stopped_s >= STOPPED_S:
            if self.target_m < width:  # closing onto something: squeeze at the limit
                self.goal_m = self.target_m
                self.squeezing = True
            self._finish()

    def _finish(self) -> None:
        self._moving = False
        self._status = DONE
