"""Joint trajectories the skills build themselves: a start spliced on, a motion reversed."""

from __future__ import annotations

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, JointTrajectory

#: Speed assumed for the short joint move that joins the arm to a trajectory (rad/s).
JOIN_SPEED_RPS = 0.5

#: Shortest time given to any joining step (s).
MIN_STEP_S = 0.05


def _join_time_s(a: FloatArray, b: FloatArray) -> float:
    return max(MIN_STEP_S, float(np.max(np.abs(b - a))) / JOIN_SPEED_RPS)


def start_from(
    trajectory: JointTrajectory, q_now: FloatArray, tolerance_rad: float
) -> JointTrajectory:
    """``trajectory`` beginning where the arm is: its first row replaced by ``q_now``.

    Raises:
        ValueError: the arm is more than ``tolerance_rad`` (on some joint) from the start.
    """
    positions = np.array(trajectory.positions, dtype=np.float64)
    error = float(np.max(np.abs(positions[0] - q_now))) if positions.size else 0.0
    if error > tolerance_rad:
        raise ValueError(f"the arm is {error:.3f} rad from the planned start")
    positions[0] = q_now
    return JointTrajectory(trajectory.joint_names, trajectory.times_s, positions)


def reverse_from(trajectory: JointTrajectory, q_now: FloatArray) -> JointTrajectory:
    """The way back along ``trajectory`` from where the arm stopped on it to its start.

    The arm may have stopped part way (a failed or preempted motion): the way back starts
    at ``q_now``, joins the nearest sample of the trajectory and retraces the samples
    before it in reverse, with their original time steps.
    """
    positions = np.asarray(trajectory.positions, dtype=np.float64)
    times = np.asarray(trajectory.times_s, dtype=np.float64)
    nearest = int(np.argmin(np.max(np.abs(positions - q_now), axis=1)))
    rows = [np.asarray(q_now, dtype=np.float64)]
    stamps = [0.0]
    t = _join_time_s(rows[0], positions[nearest])
    if float(np.max(np.abs(positions[nearest] - rows[0]))) > 1e-6:
        rows.append(positions[nearest])
        stamps.append(t)
    else:
        t = 0.0
    for k in range(nearest - 1, -1, -1):
        t += max(MIN_STEP_S / 5.0, float(times[k + 1] - times[k]))
        rows.append(positions[k])
        stamps.append(t)
    if len(rows) == 1:
        rows.append(rows[0])
        stamps.append(MIN_STEP_S)
    return JointTrajectory(trajectory.joint_names, np.array(stamps), np.array(rows))
