"""`running`: run forever (until preempted)."""

from __future__ import annotations

import logging

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import SkillSpec

LOGGER = logging.getLogger("bookbot.tree")


class Running(Skill):
    """Always RUNNING."""

    spec = SkillSpec(
        name="running",
        description="Stay RUNNING until preempted.",
        uses_drivers=False,
        outcomes=(),
    )

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.RUNNING

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if (
            new_status == py_trees.common.Status.INVALID
            and self.status == py_trees.common.Status.RUNNING
        ):
            LOGGER.info("%s: preempted, terminate() ran", self.name)
