"""`failure`: fail at once."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import Param, SkillSpec


class Failure(Skill):
    """Always FAILURE, with an optional reason as its feedback."""

    spec = SkillSpec(
        name="failure",
        description="Fail at once.",
        params={"reason": Param(str, "", description="why, shown as the node's feedback")},
        uses_drivers=False,
        instant=True,
        outcomes=("failure",),
    )

    def update(self) -> py_trees.common.Status:
        self.feedback_message = str(self.params["reason"])
        return py_trees.common.Status.FAILURE
