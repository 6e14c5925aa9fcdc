"""Building blocks of the planned motions: straight lines of a frame, phases, timing."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.errors import NoIKSolution, PlanningError
from bookbot_bt.kinematics.robot import FloatArray, Robot, frozen
from bookbot_bt.kinematics.trajectory import ArmTrajectory, time_path

#: Spacing of the IK waypoints along a straight line of the gripper (m), and of its
#: turning (rad).
LINE_STEP_M = 0.025
LINE_STEP_RAD = 0.1
#: A line step whose joints move more than this is halved (rad)...
SMOOTH_RAD = 0.12
#: ...at most this many times; past that, a jump above LINE_JUMP_RAD is refused.
MAX_HALVINGS = 4
LINE_JUMP_RAD = 0.3


@dataclass(frozen=True)
class Phase:
    """One named step of a plan.

    Attributes:
        name: e.g. "approach", "swing_down".
        description: one line for people.
        trajectory: the arm's motion (joints ``robot.arm_joint_names``), or None when the
            arm stands still.
        gripper_width_m: the opening to command in this phase, or None to leave it.
        duration_s: the phase's duration (arm motion or gripper travel).
        q_start, q_end: the full configurations before and after (read-only).
    """

    name: str
    description: str
    trajectory: ArmTrajectory | None
    gripper_width_m: float | None
    duration_s: float
    q_start: FloatArray
    q_end: FloatArray
    waypoints: tuple[FloatArray, ...] = ()


def line_path(
    robot: Robot,
    q_start: FloatArray,
    frame: str,
    T_end: Any,
    *,
    fixed: Sequence[str],
    phase: str,
    step_m: float = LINE_STEP_M,
) -> list[FloatArray]:
    """Configurations that move ``frame`` on a straight line (and a slerp) to ``T_end``.

    Each point is solved from the one before; a step that fails or makes a joint jump by
    more than ``SMOOTH_RAD`` is halved (up to ``MAX_HALVINGS`` times), so the path stays
    continuous through steep regions near singular postures.
    """
    T_start = robot.fk(q_start, frame)
    delta = pin.log6(T_start.actInv(T_end)).vector
    length = float(np.linalg.norm(T_end.translation - T_start.translation))
    angle = float(np.linalg.norm(delta[3:]))
    count = max(1, int(np.ceil(length / step_m)), int(np.ceil(angle / LINE_STEP_RAD)))
    path = [frozen(q_start)]
    for i in range(count):
        path.extend(
            _segment(
                robot,
                path[-1],
                frame,
                T_start,
                delta,
                i / count,
                (i + 1) / count,
                fixed=fixed,
                phase=phase,
                depth=0,
            )
        )
    return path


def _segment(
    robot: Robot,
    q_from: FloatArray,
    frame: str,
    T_start: Any,
    delta: np.ndarray,
    s_from: float,
    s_to: float,
    *,
    fixed: Sequence[str],
    phase: str,
    depth: int,
) -> list[FloatArray]:
    target = T_start * pin.exp6(delta * s_to)
    problem = ""
    try:
        q = robot.ik(target, frame, q0=q_from, fixed=fixed, restarts=0)
        jump = float(np.max(np.abs(q - q_from)))
        if jump <= SMOOTH_RAD:
            return [q]
        problem = f"the arm would jump {jump:.2f} rad"
    except NoIKSolution as error:
        q = None
        problem = f"{error.reason.replace('_', ' ')}: {error.detail}"
    if depth >= MAX_HALVINGS:
        if q is not None and float(np.max(np.abs(q - q_from))) <= LINE_JUMP_RAD:
            return [q]
        raise PlanningError(
            f"the {frame} cannot follow the line ({problem}, {s_to:.0%} of the way)", phase=phase
        )
    middle = 0.5 * (s_from + s_to)
    first = _segment(
        robot,
        q_from,
        frame,
        T_start,
        delta,
        s_from,
        middle,
        fixed=fixed,
        phase=phase,
        depth=depth + 1,
    )
    second = _segment(
        robot,
        first[-1],
        frame,
        T_start,
        delta,
        middle,
        s_to,
        fixed=fixed,
        phase=phase,
        depth=depth + 1,
    )
    return first + second


def arm_phase(
    robot: Robot,
    name: str,
    description: str,
    waypoints: Sequence[FloatArray],
    *,
    speed_scale: float,
    gripper_width_m: float | None = None,
) -> Phase:
    """A phase that moves the arm through full-configuration waypoints."""
    arm = [np.asarray(q)[list(robot.arm_indices)] for q in waypoints]
    trajectory = time_path(
        robot.arm_joint_names, arm, robot.velocity_limits, speed_scale=speed_scale
    )
    return Phase(
        name,
        description,
        trajectory,
        gripper_width_m,
        trajectory.duration_s,
        frozen(waypoints[0]),
        frozen(waypoints[-1]),
        tuple(frozen(q) for q in waypoints),
    )


def gripper_phase(
    robot: Robot, name: str, description: str, q: FloatArray, width_m: float, *, speed_scale: float
) -> tuple[Phase, FloatArray]:
    """A phase that only changes the gripper's opening; returns it and the new q."""
    if not 0.0 <= width_m <= robot.max_gripper_opening_m + 1e-9:
        raise PlanningError(
            f"an opening of {width_m * 1e3:.1f} mm is outside the gripper's 0 to "
            f"{robot.max_gripper_opening_m * 1e3:.1f} mm",
            phase=name,
        )
    state = robot.split(q)
    q_end = robot.configuration(state.base, state.arm, width_m)
    speed = sum(robot.joint_velocity_limits[i] for i in robot.finger_indices) * speed_scale
    duration = float(abs(width_m - state.gripper_width_m) / speed)
    return Phase(
        name, description, None, width_m, duration, frozen(q), q_end, (frozen(q), q_end)
    ), q_end
