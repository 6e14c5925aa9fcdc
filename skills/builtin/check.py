"""`check`: succeed when a blackboard value equals the expected one."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import py_trees

from skills.base import Skill
from skills.builtin.set import _absolute
from skills.spec import Param, SkillSpec


class Check(Skill):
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

    def __init__(
        self,
        name: str,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name, params, remap)
        self._key = _absolute(str(self.params["key"]))
        self.blackboard.register_key(
            self._key, access=py_trees.common.Access.READ, remap_to=self.remap.get(self._key)
        )

    def update(self) -> py_trees.common.Status:
        expected = self.params["equals"]
        try:
            value = self.blackboard.get(self._key)
        except KeyError:
            self.feedback_message = f"{self._key} is not set"
            return py_trees.common.Status.FAILURE
        if value == expected:
            self.feedback_message = f"{self._key} == {expected!r}"
            return py_trees.common.Status.SUCCESS
        self.feedback_message = f"{self._key} is {value!r}, expected {expected!r}"
        return py_trees.common.Status.FAILURE
