"""The base class of every skill: configuration, declared blackboard keys, the clock."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, ClassVar

import py_trees

from bookbot_bt.clock import Clock, SimClock
from bookbot_bt.skills.spec import SkillSpec


class Skill(py_trees.behaviour.Behaviour):
    """A configured skill node.

    Lifecycle (py_trees): ``__init__`` stores configuration; ``setup(**kwargs)`` receives
    ``clock``, ``drivers`` (a `bookbot_bt.drivers.interfaces.DriverSet`), ``robot`` (the kinematic
    model, when the spec says ``uses_robot``) and ``config``; ``initialise()`` starts a goal;
    ``update()`` polls and never blocks; ``terminate()`` cancels what it started.

    Blackboard access goes through ``self.read(key)`` / ``self.write(key, value)`` with the
    key as declared in the spec; a node's ``remap`` points a declared key elsewhere.
    """

    spec: ClassVar[SkillSpec]

    def __init__(
        self,
        name: str,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name=name)
        merged = {
            pname: param.default for pname, param in self.spec.params.items() if not param.required
        }
        merged.update(params or {})
        self.params: Mapping[str, Any] = MappingProxyType(merged)
        self.remap: Mapping[str, str] = MappingProxyType(dict(remap or {}))
        self.clock: Clock = SimClock()
        self.drivers: Any = None
        self.robot: Any = None
        self.config: Any = None
        self.blackboard = self.attach_blackboard_client(name=name)
        for key in self.spec.reads:
            self.blackboard.register_key(
                key, access=py_trees.common.Access.READ, remap_to=self.remap.get(key)
            )
        for key in self.spec.writes:
            self.blackboard.register_key(
                key, access=py_trees.common.Access.WRITE, remap_to=self.remap.get(key)
            )

    @classmethod
    def check_params(cls, given: Mapping[str, Any]) -> list[str]:
        """Problems with the parameters a node gives, taken together (each one's type and
        range are checked already); the loader reports them at the node. Default: none."""
        return []

    def setup(self, **kwargs: Any) -> None:
        """Receive the run's clock, drivers, kinematic model and config."""
        self.clock = kwargs.get("clock", self.clock)
        self.drivers = kwargs.get("drivers", self.drivers)
        self.robot = kwargs.get("robot", self.robot)
        self.config = kwargs.get("config", self.config)

    def read(self, key: str, default: Any = None) -> Any:
        """The value under a declared key, or ``default`` when it was never written."""
        try:
            return self.blackboard.get(key)
        except KeyError:
            return default

    def write(self, key: str, value: Any) -> None:
        """Write a declared key."""
        self.blackboard.set(key, value, overwrite=True)

    def has(self, key: str) -> bool:
        """Whether a declared key holds a value."""
        return bool(self.blackboard.exists(key))
