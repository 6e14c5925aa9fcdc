"""The simulated base: drives along straight lines between waypoints, with odometry drift.

Controller: at each waypoint the base turns on the spot toward the next one, drives
straight with a trapezoidal speed profile (``accel_mps2``, at most ``speed_mps``) while
steering onto the line, and at the last one turns to the goal's yaw. Its turn rate (at
most ``turn_rate``) changes at most at ``turn_accel`` (2 rad/s^2 by default), starting and
ending every turn: a real base's wheels and motors limit its acceleration, and a held
book feels it (a hand 1 m from the axis jerked to 1 rad/s within a step throws it out of
the grip). It steers by what it believes (``odometry()``), which integrates the true
wheel motion with a distance-scale error and a yaw drift per metre. At every waypoint
reached the base gets a map-based fix (its belief snaps to the truth plus
``localisation_noise_m``), as the paper's robot localises on its map between line
segments. The true pose, which the world uses, thus ends within the tolerance plus the
drift of the last segment. A base that would enter a shelf's footprint stops with FAILED.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import (
    DONE,
    IDLE,
    RUNNING,
    GoalStatus,
    MobileBase,
    Pose2D,
    failed,
)

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: Half the base's footprint (a 0.5 m square, the paper's YAMABICO), m.
BASE_HALF_M = 0.25
#: The slowest the base drives before it arrives, m/s.
CREEP_MPS = 0.01
#: Yaw within which a turn on the spot counts as done, rad.
YAW_TOLERANCE = math.radians(0.3)


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


class SimBase(MobileBase):
    """The base of the simulated robot, stepped by the world."""

    def __init__(self, world: SimWorld, start: Pose2D, rng: np.random.Generator) -> None:
        self.world = world
        self.rng = rng
        settings = world.settings
        self.max_speed_mps = settings.max_speed_mps
        self.turn_rate = settings.turn_rate
        self.accel_mps2 = settings.accel_mps2
        self.turn_accel = settings.turn_accel
        self.true_pose = start
        self.belief = start
        # a fixed odometry bias for this robot, drawn once from the seed
        self.scale_error = settings.odometry_scale_error * float(rng.uniform(-1.0, 1.0))
        self.yaw_drift = settings.odometry_yaw_drift * float(rng.uniform(-1.0, 1.0))
        self._waypoints: list[Pose2D] = []
        self._speed = 0.0
        self._turning = 0.0
        self._goal_speed = self.max_speed_mps
        self._tolerance = 0.01
        self._status: GoalStatus = IDLE
        self.travelled_m = 0.0
        self.path: list[tuple[float, float]] = [(start.x, start.y)]

    # --- the interface ---------------------------------------------------------------
    def follow_path(
        self, waypoints: Sequence[Pose2D], *, speed_mps: float = 0.3, tolerance_m: float = 0.01
    ) -> None:
        if not waypoints:
            raise ValueError("follow_path needs at least one waypoint")
        if not 0.0 < speed_mps <= self.max_speed_mps + 1e-9:
            raise LimitError(
                f"speed {speed_mps} m/s outside (0, {self.max_speed_mps}]", device=self.name
            )
        if tolerance_m <= 0.0:
            raise ValueError("tolerance_m must be positive")
        self._waypoints = list(waypoints)
        held = [b.id for b in self.world.held if b.place.value == "gripper"]
        self.world.mark("base_goal", ",".join(held))
        self._goal_speed = speed_mps
        self._tolerance = tolerance_m
        self._status = RUNNING

    def odometry(self) -> Pose2D:
        return self.belief

    def velocity(self) -> tuple[float, float]:
        return (self._speed, self._turning)

    def status(self) -> GoalStatus:
        return self._status

    def stop(self) -> None:
        self._waypoints = []
        self._speed = 0.0
        self._turning = 0.0
        if self._status.running:
            self._status = IDLE

    # --- simulation ----------------------------------------------------------------
    def step(self, dt_s: float) -> None:
        """Advance the controller and the true motion by ``dt_s``."""
        if not self._waypoints:
            self._speed = 0.0
            self._turning = 0.0
            return
        v, w = self._command(dt_s)
        self._move(v, w, dt_s)

    def _command(self, dt_s: float) -> tuple[float, float]:
        here = self.belief
        goal = self._waypoints[0]
        last = len(self._waypoints) == 1
        distance = here.distance_to(goal)
        # aim well inside the tolerance: stop within a quarter of it (at most 3 mm)
        tolerance = min(0.25 * self._tolerance, 0.003) if last else max(self._tolerance, 0.01)
        if distance > tolerance:
            heading = math.atan2(goal.y - here.y, goal.x - here.x)
            error = _wrap(heading - here.yaw)
            if abs(error) > math.radians(10.0) and self._speed < 0.02:
                self._speed = 0.0
                return 0.0, self._turn_toward(error, dt_s)
            # a trapezoid in speed, and steering onto the line
            brake = math.sqrt(2.0 * self.accel_mps2 * max(distance - 0.5 * tolerance, 0.0))
            target = max(min(self._goal_speed, brake), CREEP_MPS)
            step = self.accel_mps2 * dt_s
            self._speed = min(target, self._speed + step) if target > self._speed else target
            return self._speed, max(-self.turn_rate, min(self.turn_rate, 3.0 * error))
        self._speed = 0.0
        if not last:
            self._arrived()
            return 0.0, 0.0
        error = _wrap(goal.yaw - here.yaw)
        if abs(error) > YAW_TOLERANCE:
            return 0.0, self._turn_toward(error, dt_s)
        if abs(self._turning) > self.turn_accel * dt_s + 1e-9:
            return 0.0, 0.0  # within the tolerance: the turn slows to a stop first
        self._arrived()
        return 0.0, 0.0

    def _turn_toward(self, error: float, dt_s: float) -> float:
        rate = min(self.turn_rate, abs(error) / dt_s, math.sqrt(2.0 * self.turn_accel * abs(error)))
        return math.copysign(rate, error)

    def _arrived(self) -> None:
        self._waypoints.pop(0)
        noise = self.world.settings.localisation_noise_m
        true = self.true_pose
        self.belief = Pose2D(
            true.x + noise * float(self.rng.standard_normal()),
            true.y + noise * float(self.rng.standard_normal()),
            _wrap(true.yaw + 0.1 * noise * float(self.rng.standard_normal())),
        )
        if not self._waypoints:
            self._status = DONE
            self._turning = 0.0
            self.world.mark("base_done", f"{true.x:.3f},{true.y:.3f}")

    def _move(self, v: float, w: float, dt_s: float) -> None:
        step = self.turn_accel * dt_s  # the turn rate changes at most at turn_accel
        w = min(max(w, self._turning - step), self._turning + step)
        self._turning = w
        true = self.true_pose
        yaw_mid = true.yaw + 0.5 * w * dt_s
        new = Pose2D(
            true.x + v * dt_s * math.cos(yaw_mid),
            true.y + v * dt_s * math.sin(yaw_mid),
            _wrap(true.yaw + w * dt_s),
        )
        blocked = self.world.shelf_at(new.x, new.y, BASE_HALF_M)
        if blocked:
            self._waypoints = []
            self._speed = 0.0
            self._turning = 0.0
            self._status = failed(f"the base would hit shelf {blocked}")
            return
        self.true_pose = new
        self.travelled_m += abs(v) * dt_s
        if not self.path or math.dist(self.path[-1], (new.x, new.y)) > 0.05:
            self.path.append((new.x, new.y))
        # what the wheels report: the same motion with scale and yaw errors
        v_odo = v * (1.0 + self.scale_error)
        w_odo = w + self.yaw_drift * abs(v)
        b = self.belief
        yaw_mid = b.yaw + 0.5 * w_odo * dt_s
        self.belief = Pose2D(
            b.x + v_odo * dt_s * math.cos(yaw_mid),
            b.y + v_odo * dt_s * math.sin(yaw_mid),
            _wrap(b.yaw + w_odo * dt_s),
        )
