"""The base of builtin skills whose blackboard key is a parameter (`set`, `check`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import py_trees

from bookbot_bt.skills.base import Skill


class KeyedSkill(Skill):
    """Registers the key named by its ``key`` parameter, with ``key_access``."""

    key_access: ClassVar[py_trees.common.Access] = py_trees.common.Access.READ

    def __init__(
        self,
        name: str,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name, params, remap)
        key = str(self.params["key"])
        self.key = key if key.startswith("/") else f"/{key}"
        self.blackboard.register_key(
            self.key, access=self.key_access, remap_to=self.remap.get(self.key)
        )
