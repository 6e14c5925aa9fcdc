"""`back_off`: take the hand back out of the shelf the way it came in."""

from __future__ import annotations

from bookbot_bt.skills.spec import SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.steps import Steps


class BackOff(ArmSkill):
    """Retrace the phases of the current plan that ran, newest first (the swing down
    reversed lifts the fingers out of the gaps; the approach reversed backs away).

    Succeeds at once when no plan ran. Part of the recovery between attempts.
    """

    spec = SkillSpec(
        name="back_off",
        description="Retrace the plan's executed phases so the hand leaves the shelf.",
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far"},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        done = self.executed()
        if not done or self.read(PLAN_KEY) is None:
            self.feedback_message = "nothing to back off from"
            return
        yield from self.retrace(self.plan(), done)
        self.feedback_message = "hand clear of the shelf"
