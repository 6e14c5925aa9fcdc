"""The grasp geometry shared by taking a book out and putting it back (paper 3.2).

For a located book it solves, with the base held where it is:

- ``q_grasp``: the gripper on the book, fingers along the shelf's x (``insert_m`` past the
  spine), their sliding axis along the book's side normal (so the plates are parallel
  to the book's sides, at its lean) and centred on its mid-plane;
- ``q_up``: the same joints 1 to 5, joint 6 turned ``swing_rad`` back so the fingers
  point up (joint 6's axis is along the sliding axis, so the plates stay in the planes
  of the gaps while they swing: the tips come down on an inclined arc, figure 13b);
- ``q_pre``: the gripper ``standoff_m`` further out along the shelf's normal, fingers up;
- ``q_approach``: ``q_pre`` with the hand turned back by 90 degrees about its approach
  axis (mostly the wrist roll j4): the hand in front of the book at its lean, the
  gripper stowed along the shelf; ``turn`` is the path from it to ``q_pre``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.book import BookTarget
from bookbot_bt.kinematics.errors import NoIKSolution, PlanningError
from bookbot_bt.kinematics.motion import line_path
from bookbot_bt.kinematics.robot import SWING_JOINT, WRIST_ROLL_JOINT, FloatArray, Robot, frozen


@dataclass(frozen=True)
class GraspGeometry:
    """The key configurations of a grasp (see the module docstring) and the gripper poses."""

    T_world_grasp: Any
    q_grasp: FloatArray
    q_up: FloatArray
    q_pre: FloatArray
    q_approach: FloatArray
    turn: tuple[FloatArray, ...]
    move_in: tuple[FloatArray, ...]
    pull_axis: FloatArray


def arm_fixed(robot: Robot) -> tuple[str, ...]:
    """The joints held during a manipulation: the base and the fingers."""
    return (*robot.base_joint_names, *robot.finger_joint_names)


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _shifted(T: Any, offset_world: np.ndarray) -> Any:
    return pin.SE3(T.rotation, T.translation + offset_world)


def solve_grasp(
    robot: Robot,
    q_now: FloatArray,
    target: BookTarget,
    T_world_shelf: Any,
    *,
    width_m: float,
    insert_m: float,
    standoff_m: float,
    swing_rad: float,
    phase: str,
) -> GraspGeometry:
    """Solve the grasp configurations for ``target``; the fingers set to ``width_m``."""
    fixed = arm_fixed(robot)
    state = robot.split(q_now)
    q_start = robot.configuration(state.base, state.arm, width_m)
    reach = robot.finger_geometry.reach_m
    T_book_grasp = pin.SE3(_rot_x(-np.pi / 2), np.array([insert_m - reach, 0.0, 0.0]))
    T_grasp = target.T_world_book * T_book_grasp
    j4, j6 = robot.index(WRIST_ROLL_JOINT), robot.index(SWING_JOINT)
    seed = np.array(q_start)
    seed[j4] -= np.pi / 2
    seed[j6] = 0.0
    try:
        q_grasp = robot.ik(T_grasp, "gripper", q0=seed, fixed=fixed)
    except NoIKSolution as error:
        raise PlanningError(
            f"the grasp pose is out of the arm's reach: {error}", phase=phase
        ) from error
    pull_axis = frozen(pin.SE3(T_world_shelf).rotation[:, 0])
    q_up = _swung_up(robot, q_grasp, swing_rad, phase)
    T_up = robot.fk(q_up, "gripper")
    T_pre = _shifted(T_up, -standoff_m * np.asarray(pull_axis))
    try:
        q_pre = robot.ik(T_pre, "gripper", q0=q_up, fixed=fixed, restarts=0)
    except NoIKSolution as error:
        raise PlanningError(
            f"cannot stand off in front of the book: {error}", phase=phase
        ) from error
    line = line_path(robot, q_pre, "gripper", T_up, fixed=fixed, phase=phase)
    # The line ends on T_up, where q_up already is: end on it, so the swing is j6 alone.
    move_in = (*line[:-1], q_up)
    turn = _wrist_turn(robot, q_pre, phase)
    return GraspGeometry(T_grasp, q_grasp, q_up, q_pre, turn[0], turn, move_in, pull_axis)


def approach_path(
    robot: Robot,
    q_now: FloatArray,
    q_approach: FloatArray,
    pull_axis: FloatArray,
    *,
    clearance_m: float,
    phase: str,
) -> list[FloatArray]:
    """From ``q_now`` to a point ``clearance_m`` out from the approach pose, then straight in.

    Both stretches are straight lines of the gripper frame, the last one along the shelf's
    normal, so the hand does not sweep through the board or a book that stands out of
    the row.
    """
    fixed = arm_fixed(robot)
    T_app = robot.fk(q_approach, "gripper")
    T_far = _shifted(T_app, -clearance_m * np.asarray(pull_axis))
    # Solved outward from the approach pose, so the arm stays on the same branch.
    outward = line_path(robot, q_approach, "gripper", T_far, fixed=fixed, phase=phase)
    q_far = outward[-1]
    try:
        # The gripper on a straight line (and a slerp) from where it is, when it can...
        first = line_path(
            robot, q_now, "gripper", robot.fk(q_far, "gripper"), fixed=fixed, phase=phase
        )
        if float(np.max(np.abs(first[-1] - q_far))) > 1e-3:
            raise PlanningError("the line ends on another branch", phase=phase)
        first[-1] = q_far
    except PlanningError:
        first = [frozen(q_now), q_far]  # ...else a joint-space move, checked all the same.
    return [*first, *outward[::-1][1:]]


def _swung_up(robot: Robot, q_grasp: FloatArray, swing_rad: float, phase: str) -> FloatArray:
    """q_grasp with joint 6 turned so that the fingertips point up."""
    j6 = robot.index(SWING_JOINT)
    best: tuple[float, FloatArray] | None = None
    for sign in (1.0, -1.0):
        q = np.array(q_grasp)
        q[j6] += sign * swing_rad
        if not robot.lower_limits[j6] <= q[j6] <= robot.upper_limits[j6]:
            continue
        height = float(robot.fk(q, "gripper").rotation[2, 0])
        if best is None or height > best[0]:
            best = (height, frozen(q))
    if best is None:
        raise PlanningError(
            f"joint 6 cannot swing {np.degrees(swing_rad):.0f} deg from "
            f"{np.degrees(q_grasp[j6]):.0f} deg within its limits",
            phase=phase,
        )
    return best[1]


def _wrist_turn(robot: Robot, q_pre: FloatArray, phase: str) -> tuple[FloatArray, ...]:
    """The hand turning 90 degrees about its approach axis (x) into ``q_pre``.

    Solved backwards from ``q_pre`` as a rotation of the gripper frame (whose origin is on
    that axis) in small steps, so the arm stays on its branch; of the two turns, the one
    that starts with the hand nearest upright (camera above the swing axis) is taken.
    Returns the path from the approach pose to ``q_pre``.
    """
    T_hand = robot.fk(q_pre, "hand")
    T_hand_gripper = T_hand.actInv(robot.fk(q_pre, "gripper"))
    best: tuple[float, list[FloatArray]] | None = None
    problems = []
    for sign in (1.0, -1.0):
        turned = T_hand * pin.SE3(_rot_x(sign * np.pi / 2), np.zeros(3)) * T_hand_gripper
        try:
            path = line_path(robot, q_pre, "gripper", turned, fixed=arm_fixed(robot), phase=phase)
        except PlanningError as error:
            problems.append(str(error))
            continue
        upright = float(robot.fk(path[-1], "hand").rotation[2, 2])
        if best is None or upright > best[0]:
            best = (upright, path)
    if best is None:
        raise PlanningError(f"the wrist cannot turn 90 deg: {'; '.join(problems)}", phase=phase)
    return tuple(best[1][::-1])
