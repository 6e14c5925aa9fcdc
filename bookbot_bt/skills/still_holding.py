"""`still_holding`: the gripper still holds something (nothing was dropped on the way)."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import SkillSpec


class StillHolding(Skill):
    """SUCCESS while the gripper reports a grip; FAILURE, naming the width, when the book
    slipped out on the way (a carry is not finished until the book is at the desk)."""

    spec = SkillSpec(
        name="still_holding",
        description="Succeed while the gripper still holds something; fail if it was dropped.",
        instant=True,
    )

    def update(self) -> py_trees.common.Status:
        gripper = self.drivers.gripper
        width_m = float(gripper.width())
        if gripper.holding():
            self.feedback_message = f"still holding {width_m * 1e3:.1f} mm"
            return py_trees.common.Status.SUCCESS
        self.feedback_message = (
            f"the book was dropped on the way (the fingers at {width_m * 1e3:.1f} mm hold nothing)"
        )
        return py_trees.common.Status.FAILURE
