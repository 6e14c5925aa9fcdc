"""`running`: run forever (until preempted)."""

from __future__ import annotations

import logging

import py_trees

from skills.base import Skill
from skills.spec import SkillSpec

LOGGER = logging.getLogger("bookbot.tree")


class Running(Skill):
    """Always RUNNING."""

    spec = SkillSpec(
        name="running", description="Stay RUNNING until preempted.", uses_drivers=False
    )

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.RUNNING

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if (
            new_status == py_trees.common.Status.INVALID
            and self.status == py_trees.common.Status.RUNNING
        ):
            LOGGER.info("%s: preempted, terminate() ran", self.name)
