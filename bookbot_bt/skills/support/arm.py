"""`ArmSkill`: the base of the skills that plan with the kinematics and move the arm.

It finds the run's `Planner`, runs named phases of a plan on the arm (recording which
ones ran, so that `back_off` and `release` can retrace them), and moves to joint goals.
Like every `StepSkill`, it stops the arm when the tree preempts it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import py_trees

from bookbot_bt.drivers.interfaces import FloatArray, JointTrajectory, Pose2D
from bookbot_bt.skills.support.planner import ArmPlan, Planner, planner_for
from bookbot_bt.skills.support.steps import SkillFailed, Steps, StepSkill
from bookbot_bt.skills.support.trajectories import reverse_from, start_from
from bookbot_bt.skills.support.work import CHARGED_KEY, LAST_KEY, TOTAL_KEY, cancel_jobs, pool

#: The keys every skill that offloads work writes (bookbot_bt.skills.support.work); specs add them.
WORK_WRITES = {
    LAST_KEY: "the last offloaded job's cost (bookbot_bt.skills.support.work.WorkReport)",
    TOTAL_KEY: "wall time of all offloaded perception and planning so far (s)",
    CHARGED_KEY: "clock time charged for that work under the simulation (s)",
}

#: Blackboard key of the phases run so far, oldest first (names of the current plan).
EXECUTED_KEY = "/plan/executed"

#: Blackboard key of the current plan.
PLAN_KEY = "/plan/extraction"

#: How far the arm may be from a phase's planned start before the skill refuses (rad).
START_TOLERANCE_RAD = 0.05


class ArmSkill(StepSkill):
    """A skill that moves the arm; subclasses write `steps()` with these helpers."""

    _planner: Planner | None = None

    def planner(self) -> Planner:
        if self._planner is None:
            self._planner = planner_for(self.robot)
        return self._planner

    def preload(self) -> None:
        super().preload()
        if self.robot is not None:
            self.planner()
        pool()  # the workers' threads start now, not on the first job's tick

    def terminate(self, new_status: py_trees.common.Status) -> None:
        cancel_jobs(self)
        super().terminate(new_status)

    def base_pose(self) -> Pose2D:
        pose: Pose2D = self.drivers.base.odometry()
        return pose

    def q_arm(self) -> FloatArray:
        return np.array(self.drivers.arm.joint_positions(), dtype=np.float64)

    def plan(self) -> ArmPlan:
        plan = self.read(PLAN_KEY)
        if not isinstance(plan, ArmPlan):
            raise SkillFailed("no arm plan on the blackboard (align_hand plans one)")
        return plan

    def executed(self) -> list[str]:
        return list(self.read(EXECUTED_KEY, []) or [])

    def follow(
        self,
        trajectory: JointTrajectory,
        what: str,
        watch: Callable[[], None] | None = None,
        *,
        check_start: bool = True,
    ) -> Steps:
        """Run ``trajectory`` on the arm from where it is."""
        arm = self.drivers.arm
        if tuple(trajectory.joint_names) != tuple(arm.joint_names):
            raise SkillFailed(
                f"{what}: the plan's joints {trajectory.joint_names} are not the arm's"
                f" {tuple(arm.joint_names)}"
            )
        try:
            tolerance = START_TOLERANCE_RAD if check_start else np.inf
            joined = start_from(trajectory, self.q_arm(), tolerance)
        except ValueError as error:
            raise SkillFailed(f"{what}: {error}") from None
        yield from self.await_goal(arm, lambda: arm.follow(joined), what, watch)

    def run_phases(
        self, plan: ArmPlan, names: Sequence[str], watch: Callable[[], None] | None = None
    ) -> Steps:
        """Run the named phases of ``plan`` in order, recording each one that ran."""
        for name in names:
            trajectory = plan.phase(name)
            if trajectory is None:
                continue
            self.write(EXECUTED_KEY, [*self.executed(), name])
            yield from self.follow(trajectory, name.replace("_", " "), watch)

    def retrace(self, plan: ArmPlan, names: Sequence[str]) -> Steps:
        """Go back along the named executed phases, newest first, unrecording each."""
        for name in reversed(list(names)):
            trajectory = plan.phase(name)
            if trajectory is not None:
                back = reverse_from(trajectory, self.q_arm())
                yield from self.follow(back, f"back along {name.replace('_', ' ')}")
            done = self.executed()
            if name in done:
                done.reverse()
                done.remove(name)
                done.reverse()
            self.write(EXECUTED_KEY, done)

    def move_arm(self, q: Sequence[float] | FloatArray, what: str, **kwargs: Any) -> Steps:
        """Move the arm to joint goal ``q``."""
        arm = self.drivers.arm
        goal = [float(v) for v in q]
        yield from self.await_goal(arm, lambda: arm.move_to(goal, **kwargs), what)
