"""`running`: run forever (until preempted)."""

from __future__ import annotations

import py_trees

from skills.base import Skill
from skills.spec import SkillSpec


class Running(Skill):
    """Always RUNNING."""

    spec = SkillSpec(
        name="running", description="Stay RUNNING until preempted.", uses_drivers=False
    )

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.RUNNING
