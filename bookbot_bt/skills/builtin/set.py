"""`set`: write a value on the blackboard and succeed."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills.builtin.keyed import KeyedSkill
from bookbot_bt.skills.spec import Param, SkillSpec


class Set(KeyedSkill):
    """Write ``value`` under ``key`` (an absolute blackboard key)."""

    key_access = py_trees.common.Access.WRITE

    spec = SkillSpec(
        name="set",
        description="Write a value on the blackboard and succeed.",
        params={
            "key": Param(str, description="absolute blackboard key, e.g. /target/index"),
            "value": Param(object, description="any YAML value"),
        },
        uses_drivers=False,
        key_params=("key",),
        instant=True,
        outcomes=("success",),
    )

    def update(self) -> py_trees.common.Status:
        self.blackboard.set(self.key, self.params["value"], overwrite=True)
        self.feedback_message = f"{self.key} = {self.params['value']!r}"
        return py_trees.common.Status.SUCCESS
