"""`battery`: succeed when the battery holds enough charge for the next job."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills import Param, Skill, SkillSpec


class Battery(Skill):
    """Reads the level from the blackboard, writes whether it is enough."""

    spec = SkillSpec(
        name="battery",
        description="Succeed when the battery level is at least min_level.",
        params={
            "min_level": Param(float, 0.3, low=0.0, high=1.0, description="least charge, 0..1"),
        },
        reads={"/battery/level": "state of charge, 0..1"},
        writes={"/battery/ok": "whether the level was enough"},
        types={"/battery/ok": bool},
        uses_drivers=False,
        instant=True,
    )

    def update(self) -> py_trees.common.Status:
        level = self.read("/battery/level")
        if not isinstance(level, (int, float)):
            self.feedback_message = "no battery level on /battery/level"
            return py_trees.common.Status.FAILURE
        enough = level >= float(self.params["min_level"])
        self.write("/battery/ok", enough)
        self.feedback_message = f"level {level:.0%}, {'enough' if enough else 'too low'}"
        return py_trees.common.Status.SUCCESS if enough else py_trees.common.Status.FAILURE
