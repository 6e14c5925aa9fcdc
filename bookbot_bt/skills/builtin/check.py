"""`check`: succeed when a blackboard value equals the expected one."""

from __future__ import annotations

import py_trees

from bookbot_bt.skills.builtin.keyed import KeyedSkill
from bookbot_bt.skills.spec import Param, SkillSpec


class Check(KeyedSkill):
    """SUCCESS when ``key`` holds ``equals``; FAILURE when it differs or is missing."""

    spec = SkillSpec(
        name="check",
        description="Succeed when a blackboard value equals the expected one, else fail.",
        params={
            "key": Param(str, description="absolute blackboard key"),
            "equals": Param(object, description="the expected value"),
        },
        uses_drivers=False,
        key_params=("key",),
    )

    def update(self) -> py_trees.common.Status:
        expected = self.params["equals"]
        try:
            value = self.blackboard.get(self.key)
        except KeyError:
            self.feedback_message = f"{self.key} is not set"
            return py_trees.common.Status.FAILURE
        if value == expected:
            self.feedback_message = f"{self.key} == {expected!r}"
            return py_trees.common.Status.SUCCESS
        self.feedback_message = f"{self.key} is {value!r}, expected {expected!r}"
        return py_trees.common.Status.FAILURE
