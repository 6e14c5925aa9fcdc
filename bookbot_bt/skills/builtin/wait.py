"""`wait`: RUNNING for a while of the executive's clock, then SUCCESS."""

from __future__ import annotations

import logging

import py_trees

from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import Param, SkillSpec

LOGGER = logging.getLogger("bookbot.tree")


class Wait(Skill):
    """Wait ``seconds`` of clock time (simulated or wall, whichever the run uses)."""

    spec = SkillSpec(
        name="wait",
        description="Stay RUNNING for a time on the executive's clock, then succeed.",
        params={
            "seconds": Param(float, 1.0, unit="s", low=0.0, description="how long to wait"),
        },
        uses_drivers=False,
        outcomes=("success",),
    )

    def initialise(self) -> None:
        self._until_s = self.clock.now() + float(self.params["seconds"])

    def update(self) -> py_trees.common.Status:
        remaining_s = self._until_s - self.clock.now()
        if remaining_s <= 1e-9:
            self.feedback_message = "waited"
            return py_trees.common.Status.SUCCESS
        self.feedback_message = f"{remaining_s:.2f} s left"
        return py_trees.common.Status.RUNNING

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if (
            new_status == py_trees.common.Status.INVALID
            and self.status == py_trees.common.Status.RUNNING
        ):
            LOGGER.info("%s: preempted, terminate() ran", self.name)
