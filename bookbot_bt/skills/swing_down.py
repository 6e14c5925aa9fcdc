"""`swing_down`: turn the wrist and swing the gripper down over the book by joint 6."""

from __future__ import annotations

import numpy as np

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, START_TOLERANCE_RAD, ArmSkill
from bookbot_bt.skills.support.causes import CAUSE_WRITES, fail
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.trajectories import start_from


class SwingDown(ArmSkill):
    """Run the plan's "swing_down" phase: wrist turned 90 degrees, gripper swung down by
    joint 6 alone on an inclined path into the gaps on both sides of the book (the
    paper's figure 13b), checking on every tick that no finger has landed on a spine.

    A finger landing on a book shows in the joints: the arm reports a stall, or a joint
    falls behind the planned motion by more than ``max_error_rad`` (a load the motion
    did not plan for). The arm is then stopped at once, before the finger pushes the book
    farther, and the skill fails with cause "stall"; the recovery lifts the fingers out.
    """

    spec = SkillSpec(
        name="swing_down",
        description="Swing the open gripper down over the book by joint 6 (inclined entry).",
        params={
            "max_error_rad": Param(
                float,
                0.08,
                unit="rad",
                low=0.005,
                high=1.0,
                description="a joint this far behind the planned motion means a finger landed",
            ),
        },
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far", **CAUSE_WRITES},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        plan = self.plan()
        trajectory = plan.phase("swing_down")
        if trajectory is None:
            raise SkillFailed("the plan has no swing_down phase")
        arm = self.drivers.arm
        try:
            joined = start_from(trajectory, self.q_arm(), START_TOLERANCE_RAD)
        except ValueError as error:
            raise SkillFailed(f"swing down: {error}") from None
        self.write(EXECUTED_KEY, [*self.executed(), "swing_down"])
        started_s = self.clock.now()
        limit = float(self.params["max_error_rad"])
        names = tuple(arm.joint_names)

        def watch() -> None:
            t_s = min(self.clock.now() - started_s, joined.duration_s)
            error = np.abs(self.q_arm() - joined.sample(t_s))
            worst = int(np.argmax(error))
            if float(error[worst]) > limit:
                raise fail(
                    self,
                    "stall",
                    f"swing down: {names[worst]} is {float(error[worst]):.3f} rad behind the"
                    " plan: a finger landed on a book",
                )

        try:
            yield from self.await_goal(arm, lambda: arm.follow(joined), "swing down", watch)
        except SkillFailed as error:
            if "stall" in str(error) or "landed" in str(error):
                raise fail(self, "stall", str(error)) from None
            raise
        self.feedback_message = "fingers beside the book"
