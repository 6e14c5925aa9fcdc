"""`success`: succeed at once."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import SkillSpec


class Success(Skill):
    """Always SUCCESS."""

    spec = SkillSpec(
        name="success",
        description="Succeed at once.",
        uses_drivers=False,
        instant=True,
        outcomes=("success",),
    )

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.SUCCESS
