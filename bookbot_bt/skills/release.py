"""`release`: let go of the book, putting it back first if it was pulled out."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.steps import Steps

#: Phases that take the book out of its place; undone before letting go.
OUT_PHASES = ("pull", "lift", "carry")


class Release(ArmSkill):
    """Open the fingers a little wider than they are.

    The recovery of a failed attempt starts here. If the hand still holds something it
    pulled out (a wrong book, or the right one that failed the check), ``put_back``
    first retraces the pull and lift, so the book goes back where it came from instead
    of falling to the floor.
    """

    spec = SkillSpec(
        name="release",
        description="Open the gripper; a book pulled out is first put back where it was.",
        params={
            "margin_m": Param(
                float, 0.006, unit="m", low=0.0, high=0.03, description="opening beyond the grip"
            ),
            "max_width_m": Param(
                float, 0.07, unit="m", low=0.01, high=0.1, description="the widest opening"
            ),
            "put_back": Param(bool, True, description="retrace pull and lift before opening"),
        },
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far"},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        gripper = self.drivers.gripper
        out = [name for name in self.executed() if name in OUT_PHASES]
        if bool(self.params["put_back"]) and out and gripper.holding():
            yield from self.retrace(self.plan(), out)
        width_m = min(
            float(gripper.width()) + float(self.params["margin_m"]),
            float(self.params["max_width_m"]),
        )
        yield from self.await_goal(
            gripper, lambda: gripper.open_to(width_m), f"opening to {width_m * 1e3:.1f} mm"
        )
        self.feedback_message = "released"
