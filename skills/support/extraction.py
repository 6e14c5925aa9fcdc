"""The paper's extraction (section 3.2) planned on the robot's model with the base still.

Used by `KinematicsPlanner` while `bookbot_bt.kinematics` offers no extraction planner of
its own. Everything is planned in a work frame at the target's spine: origin where the
laser line crosses the middle of the spine, x into the shelf (the camera's forward
direction made horizontal), z up. The base does not move: a base move re-localises it
by a few millimetres, more than the 2 mm within which the fingers enter the gaps.

Phases (joint rows of the model's q; the skills keep the arm's columns):

- ``approach``: to a pose in front of the spine with the wrist rolled 90 degrees (the
  opening axis along the shelf, tilted by the book's lean) and the fingers raised,
  then straight in to the swing's start.
- ``swing_down``: joint 6 alone swings the fingers down from above into the gaps beside
  the book, on an arc (the paper's figure 13b), ending ``inclination`` below horizontal.
- ``pull``: straight back along -x, out of the shelf; ``lift``: straight up.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from drivers.interfaces import FloatArray

#: Fraction of each joint's velocity limit the plans use.
SPEED_FRACTION = 0.4


@dataclass(frozen=True)
class ExtractionSettings:
    """Geometry of the motion (metres, radians)."""

    standoff_m: float = 0.055  # swing axis in front of the spine face
    grasp_height_m: float = 0.015  # swing axis above the stripe
    inclination: float = math.radians(12.0)  # fingers below horizontal at the end
    raised: float = math.radians(92.0)  # fingers above horizontal at the swing's start
    clear_m: float = 0.10  # the approach starts this far further out
    pull_m: float = 0.27  # out of the shelf (books are up to 0.225 m deep)
    lift_m: float = 0.03


@dataclass(frozen=True)
class Segment:
    """Rows of the model's q with their times from the segment's start."""

    times_s: FloatArray
    rows: FloatArray


def _rotation(x_axis: FloatArray, z_axis: FloatArray) -> FloatArray:
    z = z_axis / np.linalg.norm(z_axis)
    x = x_axis - float(x_axis @ z) * z
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


class ExtractionPlanner:
    """Plans the phases for one book on one model."""

    def __init__(self, robot: Any, settings: ExtractionSettings | None = None) -> None:
        self.robot = robot
        self.settings = settings or ExtractionSettings()
        self.fixed = (*robot.base_joint_names, *robot.finger_joint_names)
        self.speed = SPEED_FRACTION * np.asarray(robot.joint_velocity_limits, dtype=np.float64)

    # -- frames -------------------------------------------------------------------
    def work_frame(self, book: Any, T_world_camera: FloatArray) -> FloatArray:
        """4 x 4 pose of the work frame in the world."""
        x_c = float(book.spine_x)
        z_c = -float(self.robot.laser_baseline_m) + x_c * math.tan(float(self.robot.laser_tilt_rad))
        origin = T_world_camera @ np.array([x_c, 0.5 * (book.y_left + book.y_right), z_c, 1.0])
        forward = np.array(T_world_camera[:3, 0], dtype=np.float64)
        forward[2] = 0.0
        forward /= np.linalg.norm(forward)
        T = np.eye(4)
        T[:3, :3] = _rotation(forward, np.array([0.0, 0.0, 1.0]))
        T[:3, 3] = origin[:3]
        return T

    def gripper_target(self, T_work: FloatArray, lean: float, side: float, out_m: float) -> Any:
        """The gripper's pose at the swing's end (``out_m`` further out along -x)."""
        import pinocchio as pin

        s = self.settings
        height = s.grasp_height_m
        point = np.array([-(s.standoff_m + out_m), height * math.tan(lean), height])
        normal = np.array([0.0, math.cos(lean), -math.sin(lean)]) * side
        fingers = np.array([math.cos(s.inclination), 0.0, -math.sin(s.inclination)])
        R = T_work[:3, :3] @ _rotation(fingers, normal)
        return pin.SE3(R, T_work[:3, :3] @ point + T_work[:3, 3])

    # -- solving --------------------------------------------------------------------
    def solve(self, target: Any, q0: FloatArray, frame: str = "gripper") -> FloatArray:
        q: FloatArray = self.robot.ik(target, frame, q0=q0, fixed=self.fixed)
        return q

    def line(self, q_from: FloatArray, offset: FloatArray, steps: int) -> list[FloatArray]:
        """IK along a straight line of the gripper frame, orientation held."""
        import pinocchio as pin

        start = self.robot.fk(q_from, "gripper")
        rows = []
        q = q_from
        for k in range(1, steps + 1):
            target = pin.SE3(start.rotation, start.translation + offset * (k / steps))
            q = self.solve(target, q)
            rows.append(q)
        return rows

    def timed(self, rows: Sequence[FloatArray]) -> Segment:
        """Times for joint rows, each step at the planned fraction of the limits."""
        times = [0.0]
        for a, b in itertools.pairwise(rows):
            dt = float(np.max(np.abs(np.asarray(b) - np.asarray(a)) / self.speed))
            times.append(times[-1] + max(dt, 0.02))
        return Segment(np.array(times), np.array(rows, dtype=np.float64))

    def joint_move(self, q_from: FloatArray, q_to: FloatArray, steps: int = 10) -> Segment:
        rows = [q_from + (q_to - q_from) * (k / steps) for k in range(steps + 1)]
        return self.timed(rows)

    # -- the plan -------------------------------------------------------------------
    def plan(
        self, book: Any, T_world_camera: FloatArray, q_now: FloatArray, width_m: float
    ) -> dict[str, Segment]:
        """The extraction's phases from ``q_now`` (fingers set to ``width_m``)."""
        from bookbot_bt.kinematics import NoIKSolution

        robot = self.robot
        s = self.settings
        q_now = np.array(q_now, dtype=np.float64)
        for name in robot.finger_joint_names:
            q_now[robot.index(name)] = 0.5 * width_m
        T_work = self.work_frame(book, T_world_camera)
        j6 = robot.index("j6")
        error: Exception | None = None
        for side in (1.0, -1.0):
            try:
                q_end = self.solve(self.gripper_target(T_work, float(book.lean), side, 0.0), q_now)
                q_start = self._raised(q_end, j6)
                break
            except (NoIKSolution, ValueError) as problem:
                error = problem
        else:
            raise error if error is not None else ValueError("no grasp pose")
        back = -T_work[:3, 0]
        start_pose = robot.fk(q_start, "gripper")
        import pinocchio as pin

        pre = pin.SE3(start_pose.rotation, start_pose.translation + back * s.clear_m)
        q_pre = self.solve(pre, q_start)
        approach_in = self.line(q_pre, -back * s.clear_m, 4)
        approach = self.joint_move(q_now, q_pre)
        approach = Segment(
            np.concatenate(
                [
                    approach.times_s,
                    approach.times_s[-1] + self.timed([q_pre, *approach_in]).times_s[1:],
                ]
            ),
            np.vstack([approach.rows, np.array(approach_in)]),
        )
        swing = self.joint_move(q_start, q_end, steps=12)
        pull_rows = self.line(q_end, back * s.pull_m, 12)
        pull = self.timed([q_end, *pull_rows])
        lift_rows = self.line(pull_rows[-1], np.array([0.0, 0.0, s.lift_m]), 3)
        lift = self.timed([pull_rows[-1], *lift_rows])
        return {"approach": approach, "swing_down": swing, "pull": pull, "lift": lift}

    def plan_return(
        self, book: Any, T_world_camera: FloatArray, q_now: FloatArray, width_m: float
    ) -> dict[str, Segment]:
        """Putting the held book back where ``book`` marks the slot: the extraction reversed.

        ``approach`` goes to where the extraction's lift ended, ``insert`` retraces the
        lift and the pull (the book slides in), and after the fingers open ``retreat``
        swings them up by joint 6 and backs out the way the approach came in.
        """
        phases = self.plan(book, T_world_camera, q_now, width_m)
        lift, pull, swing = phases["lift"], phases["pull"], phases["swing_down"]
        q_now = np.array(q_now, dtype=np.float64)
        approach = self.joint_move(q_now, lift.rows[-1])
        insert = self.timed([*lift.rows[::-1], *pull.rows[::-1][1:]])
        out = phases["approach"].rows[::-1]
        retreat = self.timed([*swing.rows[::-1], *out[1:]])
        return {"approach": approach, "insert": insert, "retreat": retreat}

    def _raised(self, q_end: FloatArray, j6: int) -> FloatArray:
        """q_end with the fingers swung up to ``raised`` above horizontal by joint 6 alone.

        Raised past vertical, the plates (30 mm wide) stay in front of every spine while
        the hand comes in and the fingers open.
        """
        robot = self.robot
        best: FloatArray | None = None
        best_z = -math.inf
        for sign in (1.0, -1.0):
            q = np.array(q_end)
            q[j6] += sign * (self.settings.raised + self.settings.inclination)
            if not robot.lower_limits[j6] <= q[j6] <= robot.upper_limits[j6]:
                continue
            z = float(robot.fk(q, "finger_left_tip").translation[2])
            if z > best_z:
                best, best_z = q, z
        if best is None:
            raise ValueError("joint 6 cannot raise the fingers within its limits")
        return best
