"""`back_off`: take the hand back out of the shelf the way it came in."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.steps import Steps

#: The fingers stand wider than the plan's opening when they are this much wider (m).
WIDER_M = 0.0005


class BackOff(ArmSkill):
    """Retrace the phases of the current plan that ran, newest first (the swing down
    reversed lifts the fingers out of the gaps; the approach reversed backs away).

    With ``narrow``, fingers that hold nothing and stand wider than the opening the plan
    was made for (a recovery opened them after a press) first close to that opening
    before the swing is retraced: they came down at it, and wider, a finger beside a flush
    neighbour reaches into it, so that the lift drags the row against the side panel and
    the arm stalls.

    Succeeds at once when no plan ran. Part of the recovery between attempts.
    """

    spec = SkillSpec(
        name="back_off",
        description="Retrace the plan's executed phases so the hand leaves the shelf.",
        params={
            "narrow": Param(
                bool,
                True,
                description="close empty fingers to the plan's opening before lifting them"
                " out along the swing (false: lift them out as they stand)",
            ),
        },
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far"},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        done = self.executed()
        if not done or self.read(PLAN_KEY) is None:
            self.feedback_message = "nothing to back off from"
            return
        plan = self.plan()
        gripper = self.drivers.gripper
        width_m = float(plan.gripper_width_m)
        if (
            bool(self.params["narrow"])
            and "swing_down" in done
            and not gripper.holding()
            and float(gripper.width()) > width_m + WIDER_M
        ):
            yield from self.await_goal(
                gripper,
                lambda: gripper.open_to(width_m),
                f"closing to {width_m * 1e3:.1f} mm, the opening the fingers came down at",
            )
        yield from self.retrace(plan, done)
        self.feedback_message = "hand clear of the shelf"
