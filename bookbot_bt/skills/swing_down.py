"""`swing_down`: turn the wrist and swing the gripper down over the book by joint 6."""

from __future__ import annotations

from bookbot_bt.skills.spec import SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.steps import SkillFailed, Steps


class SwingDown(ArmSkill):
    """Run the plan's "swing_down" phase: wrist turned 90 degrees, gripper swung down by
    joint 6 alone on an inclined path into the gaps on both sides of the book (the
    paper's figure 13b). FAILURE if the arm reports one (a finger landing on a book)."""

    spec = SkillSpec(
        name="swing_down",
        description="Swing the open gripper down over the book by joint 6 (inclined entry).",
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far"},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        plan = self.plan()
        if plan.phase("swing_down") is None:
            raise SkillFailed("the plan has no swing_down phase")
        yield from self.run_phases(plan, ["swing_down"])
        self.feedback_message = "fingers beside the book"
