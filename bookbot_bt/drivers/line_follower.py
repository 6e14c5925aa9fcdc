"""Following straight lines between waypoints to a goal pose (pure controller).

The base drives along each segment from where it started (or the previous waypoint) to
the next waypoint, steering toward the line (a Stanley-like law: heading error plus the
arctangent of the cross-track error), at up to ``speed_mps`` and slowing down so that it
can stop at the last waypoint (deceleration ``decel_mps2``). The last ``approach_m`` it
steers at the goal point itself (backing up when it lies behind), so that a cross-track
offset the line law would remove only slowly is closed too; within ``tolerance_m`` it turns
on the spot to the goal's yaw. `command` maps the present pose to
a forward speed and a turn rate; `done` says whether the goal pose is reached.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.odometry import wrap_angle


@dataclass(frozen=True)
class FollowerGains:
    """Gains and bounds of the line follower."""

    heading_gain: float = 2.0
    cross_track_gain: float = 3.0
    yaw_gain: float = 2.0
    decel_mps2: float = 0.3
    max_turn_radps: float = 1.0
    yaw_tolerance_rad: float = 0.02
    #: Slowest final turn, so that the last hundredths of a radian do not take long.
    min_turn_radps: float = 0.15
    #: Turn on the spot first when the heading is off by more than this.
    spot_turn_rad: float = 0.3
    #: Within this distance of the last waypoint, steer at the point itself.
    approach_m: float = 0.1
    #: Speed per metre of distance during the approach (1/s).
    approach_gain: float = 1.0


class LineFollower:
    """Drive along the lines through ``waypoints`` from ``start``; stop at the last."""

    def __init__(
        self,
        start: Pose2D,
        waypoints: Sequence[Pose2D],
        *,
        speed_mps: float,
        tolerance_m: float,
        gains: FollowerGains | None = None,
    ) -> None:
        if not waypoints:
            raise ValueError("no waypoints")
        self.gains = gains if gains is not None else FollowerGains()
        self.speed_mps = speed_mps
        self.tolerance_m = tolerance_m
        self.goal = waypoints[-1]
        corners = [start, *waypoints]
        self.segments = [(a, b) for a, b in itertools.pairwise(corners) if a.distance_to(b) > 1e-9]
        self.index = 0
        self.arrived = not self.segments
        self.done = False

    @property
    def length_m(self) -> float:
        """The length of the path."""
        return sum(a.distance_to(b) for a, b in self.segments)

    def command(self, pose: Pose2D) -> tuple[float, float]:
        """Forward speed (m/s) and turn rate (rad/s) for the base at ``pose``."""
        g = self.gains
        if not self.arrived and pose.distance_to(self.goal) <= self.tolerance_m:
            self.arrived = True
        if self.arrived:
            error = wrap_angle(self.goal.yaw - pose.yaw)
            if abs(error) <= g.yaw_tolerance_rad:
                self.done = True
                return 0.0, 0.0
            rate = max(abs(g.yaw_gain * error), g.min_turn_radps)
            return 0.0, math.copysign(min(rate, g.max_turn_radps), error)
        a, b = self.segments[self.index]
        last = self.index == len(self.segments) - 1
        if last and pose.distance_to(b) <= g.approach_m:
            return self._approach(pose, b)
        length = a.distance_to(b)
        ux, uy = (b.x - a.x) / length, (b.y - a.y) / length
        dx, dy = pose.x - a.x, pose.y - a.y
        along = dx * ux + dy * uy
        cross = ux * dy - uy * dx  # > 0 when the base is left of the line
        remaining = length - along
        if not last and remaining <= self.tolerance_m:
            self.index += 1
            return self.command(pose)
        heading = math.atan2(uy, ux) - math.atan(g.cross_track_gain * cross)
        heading_error = wrap_angle(heading - pose.yaw)
        turn = _clamp(g.heading_gain * heading_error, g.max_turn_radps)
        if abs(heading_error) > g.spot_turn_rad:
            return 0.0, turn
        speed = self.speed_mps
        if last:
            speed = min(speed, math.sqrt(2.0 * g.decel_mps2 * max(remaining, 0.0)) + 0.02)
        return speed * math.cos(heading_error), turn

    def _approach(self, pose: Pose2D, goal: Pose2D) -> tuple[float, float]:
        """The last few centimetres: steer straight at the goal point, backing up if behind."""
        g = self.gains
        distance = pose.distance_to(goal)
        error = wrap_angle(math.atan2(goal.y - pose.y, goal.x - pose.x) - pose.yaw)
        direction = 1.0
        if abs(error) > math.pi / 2:  # the goal is behind: reverse onto it
            error = wrap_angle(error - math.pi)
            direction = -1.0
        turn = _clamp(g.heading_gain * error, g.max_turn_radps)
        if abs(error) > g.spot_turn_rad:
            return 0.0, turn
        speed = min(self.speed_mps, g.approach_gain * distance + 0.01)
        return direction * speed * math.cos(error), turn


def _clamp(value: float, bound: float) -> float:
    return max(-bound, min(bound, value))
