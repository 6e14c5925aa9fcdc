"""`log`: write a message to the run's log and succeed."""

from __future__ import annotations

import logging

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import Param, SkillSpec

LOGGER = logging.getLogger("bookbot.tree")


class Log(Skill):
    """Log ``message`` (it also becomes the node's feedback) and succeed."""

    spec = SkillSpec(
        name="log",
        description="Log a message and succeed.",
        params={
            "message": Param(str, description="the text to log"),
            "level": Param(
                str, "info", choices=("debug", "info", "warning", "error"), description="log level"
            ),
        },
        uses_drivers=False,
        instant=True,
        outcomes=("success",),
    )

    def update(self) -> py_trees.common.Status:
        message = str(self.params["message"])
        LOGGER.log(getattr(logging, str(self.params["level"]).upper()), message)
        self.feedback_message = message
        return py_trees.common.Status.SUCCESS
