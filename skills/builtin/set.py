"""`set`: write a value on the blackboard and succeed."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import py_trees

from skills.base import Skill
from skills.spec import Param, SkillSpec


class Set(Skill):
    """Write ``value`` under ``key`` (an absolute blackboard key)."""

    spec = SkillSpec(
        name="set",
        description="Write a value on the blackboard and succeed.",
        params={
            "key": Param(str, description="absolute blackboard key, e.g. /target/index"),
            "value": Param(object, description="any YAML value"),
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
            self._key, access=py_trees.common.Access.WRITE, remap_to=self.remap.get(self._key)
        )

    def update(self) -> py_trees.common.Status:
        self.blackboard.set(self._key, self.params["value"], overwrite=True)
        self.feedback_message = f"{self._key} = {self.params['value']!r}"
        return py_trees.common.Status.SUCCESS


def _absolute(key: str) -> str:
    return key if key.startswith("/") else f"/{key}"
