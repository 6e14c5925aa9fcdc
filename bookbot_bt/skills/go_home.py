"""`go_home`: move the arm to one of its rest poses."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import ArmSkill
from bookbot_bt.skills.support.steps import Steps


class GoHome(ArmSkill):
    """Move the arm to its "home" pose (tucked for driving) or its "carry" pose."""

    spec = SkillSpec(
        name="go_home",
        description="Move the arm to its home (tucked) or carry pose.",
        params={
            "pose": Param(str, "home", choices=("home", "carry"), description="the rest pose"),
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        name = str(self.params["pose"])
        q = self.planner().named_pose(name)
        yield from self.move_arm(q, f"arm to its {name} pose")
        self.feedback_message = f"arm at {name}"
