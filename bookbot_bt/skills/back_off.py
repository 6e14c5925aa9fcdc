"""`back_off`: take the hand back out of the shelf the way it came in."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.planner import ArmPlan
from bookbot_bt.skills.support.steps import SkillFailed, Steps

#: The fingers stand wider than the plan's opening when they are this much wider (m).
WIDER_M = 0.0005


class BackOff(ArmSkill):
    """Retrace the phases of the current plan that ran, newest first (the swing down
    reversed lifts the fingers out of the gaps; the approach reversed backs away).

    With ``narrow``, fingers that hold nothing and stand wider than the opening the plan
    was made for (a recovery opened them after a press) first close to that opening
    before the swing is retraced: they came down at it, and wider, a finger beside a flush
    neighbour reaches into it, so that the lift drags the row against the side panel and
    the arm stalls. When the lift out along the swing stalls all the same (the servos'
    overload: a finger pressing a neighbour the row holds fast), empty fingers close by
    ``unstick_m`` more, away from the neighbours and still clear of the book between them,
    and the lift is tried again from where the arm stopped, once: a stall here would end
    the fetch, where the retry it leads to may well succeed.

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
            "unstick_m": Param(
                float,
                0.006,
                unit="m",
                low=0.0,
                high=0.02,
                description="after a stall lifting the fingers out, close empty fingers this"
                " much below the plan's opening and try once more (0 = fail at once)",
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
        try:
            yield from self.retrace(plan, done)
        except SkillFailed as error:
            if not self._may_unstick(plan, str(error)):
                raise
            width_m = float(plan.gripper_width_m) - float(self.params["unstick_m"])
            yield from self.await_goal(
                gripper,
                lambda: gripper.open_to(width_m),
                f"closing to {width_m * 1e3:.1f} mm after a stall lifting the fingers out",
            )
            yield from self.retrace(plan, self.executed())
            self.feedback_message = f"hand clear of the shelf (after {error})"
            return
        self.feedback_message = "hand clear of the shelf"

    def _may_unstick(self, plan: ArmPlan, message: str) -> bool:
        """Whether a failed retrace is a stall of the lift along the swing that closing empty
        fingers may free."""
        gripper = self.drivers.gripper
        return (
            float(self.params["unstick_m"]) > 0.0
            and "overload" in message
            and "swing_down" in self.executed()
            and not gripper.holding()
            and float(plan.gripper_width_m) - float(self.params["unstick_m"]) > 0.0
        )
