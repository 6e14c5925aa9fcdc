"""The simulated gripper: two plates that open and close over time and stop on contact.

``open_to`` moves the fingers at ``gripper_speed_mps``; closing onto a book stops there.
``grasp`` closes until the fingers touch what lies between them (the world's
`bookbot_bt.drivers.sim.grip.close_on`), or closes fully on nothing. ``holding()`` is what the motor
current tells: the fingers are stopped on something. Opening while holding lets go.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import DONE, IDLE, RUNNING, GoalStatus, Gripper

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld


class SimGripper(Gripper):
    """The gripper of the simulated robot, stepped by the world."""

    def __init__(self, world: SimWorld, max_opening_m: float, speed_mps: float) -> None:
        self.world = world
        self.max_opening_m = max_opening_m
        self.speed_mps = speed_mps
        self.opening_m = 0.0
        self.target_m = 0.0
        self.force_n = 10.0
        self.contact_m: float | None = None  # where the fingers will meet the books
        self._moving = False
        self._status: GoalStatus = IDLE
        self._holding = False

    def open_to(self, width_m: float) -> None:
        if not 0.0 <= width_m <= self.max_opening_m + 1e-9:
            raise LimitError(
                f"opening {width_m * 1e3:.1f} mm outside [0, {self.max_opening_m * 1e3:.1f}] mm",
                device=self.name,
            )
        if self._holding and width_m > self.opening_m + 1e-5:
            self.world.release()
            self._holding = False
        if width_m > self.opening_m or not self._holding:
            # the fingers open for a new approach (an open hand told to open starts one too:
            # a book a finger tipped before, while the hand let go or backed off, was not
            # tipped by this approach; seen on `paper` seed 7010, where the retry's clean
            # grasp of a book tipped during the put-back counted as off-centre and fell)
            self.world.approach_s = self.world.now_s
        self._start(width_m, force_n=10.0)

    def grasp(self, *, force_n: float = 10.0) -> None:
        if force_n <= 0.0:
            raise LimitError("grasp force must be positive", device=self.name)
        if self._holding:
            self._status = DONE
            return
        self.world.mark("grasp")
        self._start(0.0, force_n=force_n)

    def _start(self, width_m: float, *, force_n: float) -> None:
        self.target_m = width_m
        self.force_n = force_n
        self.contact_m = None
        if width_m < self.opening_m:
            self.contact_m = self.world.contact_width(self.opening_m)
        self._moving = True
        self._status = RUNNING

    def width(self) -> float:
        return self.opening_m

    def holding(self) -> bool:
        return self._holding

    def status(self) -> GoalStatus:
        return self._status

    def stop(self) -> None:
        self._moving = False
        if self._status.running:
            self._status = IDLE

    # --- simulation ------------------------------------------------------------------
    def step(self, dt_s: float) -> None:
        """Move the fingers by ``dt_s``; stop on contact and tell the world."""
        if not self._moving:
            return
        step = self.speed_mps * dt_s
        if self.target_m >= self.opening_m:
            self.opening_m = min(self.target_m, self.opening_m + step)
        else:
            new = max(self.target_m, self.opening_m - step)
            if self.contact_m is not None and new <= self.contact_m:
                self.opening_m = self.contact_m
                self._moving = False
                self._holding = self.world.attach(self.force_n)
                self._status = DONE
                return
            self.opening_m = new
        if abs(self.opening_m - self.target_m) < 1e-9:
            self._moving = False
            self._status = DONE

    def lost_grip(self) -> None:
        """The held book slipped out: the fingers close on nothing."""
        self._holding = False
        self.target_m = 0.0
        self.contact_m = None
        self._moving = True
