"""Feeling a finger press on a book through the servos' load readings.

A finger that lands on a spine's top drags the book back only by pressing down on it
(its pad's friction on the cover must beat the board's under the book): several newtons,
which the arm's servos hold as torque. On a joint the plan moves, that torque hides in
the load the motion itself takes (a servo's load grows with its tracking error); on a
joint the plan holds still it stands out of the readings' noise. So `TouchWatch` compares
the joints the plan holds still with their free load, the mean of readings taken with the
arm at rest just before the motion (``free``: gravity's share, in a world that has it):
once a joint has come to rest (``settle_s`` after the plan and the joint stopped moving),
it is touching when the mean of its last ``window`` readings departs from its free load
by more than ``threshold`` (a fraction of the rated torque). A joint the plan moves again
starts over.

With the readings' noise sigma, the departure's noise is sigma sqrt(1/window + 1/n_free):
a threshold of 0.07 over 6 readings against 6 free ones is 4 sigma at the 0.03 of the
simulated servos (a false alarm in a few hundred swings); `swing_down` uses 10 readings
(half a second at 20 Hz: a press that lasts, not a finger glancing off a spine's edge into
the gap). Half a second is also how long a finger drags a book back at the swing's speed
before the full window is in: measured on `paper` seed 7015, a press began as the joints
came to rest and was felt 0.55 s later, the neighbour pushed 66 mm back into the shelf
(beyond the 40 mm behind the row's front where perception looks for spines, so no later
look saw it again). So with ``least`` the mean of the last ``k`` readings, for every ``k``
from ``least`` to ``window``, is tested against the threshold scaled by ``sqrt(window / k)``:
the same or fewer sigmas of noise (5.7 sigma for 4 readings at 0.07 over 10), a strong press
felt in a fifth of a second, a weak one as before. A press of 3 to 8 N at half a metre
from the shoulder shows as 0.05 to 0.15: books over about 0.25 kg are felt, lighter ones may not be.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, JointTrajectory

#: A joint whose planned speed is under this is held still by the plan (rad/s).
STILL_PLAN_RPS = 0.01
#: ... and whose measured speed is under this has come to rest (rad/s).
STILL_RPS = 0.01


@dataclass
class TouchWatch:
    """The load watch over one trajectory (one per swing).

    Attributes:
        trajectory: the motion watched (its times from 0).
        free: each joint's load with the arm at rest before it (mean of readings).
    """

    trajectory: JointTrajectory
    free: FloatArray
    threshold: float = 0.07
    window: int = 6
    least: int | None = None
    settle_s: float = 0.15
    _still_since: list[float | None] = field(default_factory=list)
    _recent: list[deque[float]] = field(default_factory=list)

    def __post_init__(self) -> None:
        n = len(self.trajectory.joint_names)
        self._still_since = [None] * n
        self._recent = [deque(maxlen=self.window) for _ in range(n)]

    def planned_speed(self, t_s: float, dt_s: float = 0.05) -> FloatArray:
        """Each joint's planned speed about ``t_s`` (rad/s)."""
        ahead = self.trajectory.sample(t_s + dt_s)
        behind = self.trajectory.sample(max(0.0, t_s - dt_s))
        out: FloatArray = np.abs(ahead - behind) / (2.0 * dt_s)
        return out

    def update(self, t_s: float, loads: FloatArray, speeds: FloatArray) -> tuple[int, float] | None:
        """Add one tick's readings at trajectory time ``t_s``; the joint touching and its
        load's departure from its free load, or None."""
        planned = self.planned_speed(t_s)
        for i, load in enumerate(np.nan_to_num(np.asarray(loads, dtype=float))):
            if planned[i] >= STILL_PLAN_RPS or abs(float(speeds[i])) >= STILL_RPS:
                self._still_since[i] = None
                self._recent[i].clear()
                continue
            since = self._still_since[i]
            if since is None:
                self._still_since[i] = since = t_s
            if t_s - since < self.settle_s:
                continue
            self._recent[i].append(float(load))
            felt = self._departure(i)
            if felt is not None:
                return i, felt
        return None

    def _departure(self, i: int) -> float | None:
        """Joint ``i``'s departure from its free load when a window of its latest readings
        (``window``, or with ``least`` any from ``least`` up) shows a press, else None."""
        recent = list(self._recent[i])
        shortest = self.window if self.least is None else max(1, min(self.least, self.window))
        for k in range(shortest, len(recent) + 1):
            departure = float(np.mean(recent[-k:])) - float(self.free[i])
            if abs(departure) > self.threshold * math.sqrt(self.window / k):
                return departure
        return None
