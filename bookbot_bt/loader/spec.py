"""What a tree file says, checked but not yet built: `TreeFile` and its `NodeSpec` tree."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bookbot_bt.loader.yamlpos import Position
from bookbot_bt.skills.spec import Param

#: Composite kinds and the py_trees class each builds.
COMPOSITES = ("sequence", "selector", "fallback", "parallel")
#: Decorator kinds -> their one setting (None: no setting).
DECORATORS: dict[str, str | None] = {
    "retry": "attempts",
    "timeout": "seconds",
    "repeat": "times",
    "invert": None,
    "force_success": None,
    "force_failure": None,
}
SUBTREE = "subtree"
NODE_KINDS = (*COMPOSITES, *DECORATORS, SUBTREE)

#: The settings of decorators, as parameters (so that `$p` values are checked alike).
DECORATOR_PARAMS: dict[str, Param] = {
    "attempts": Param(int, low=1, description="attempts in all"),
    "seconds": Param(float, unit="s", low=0.0, description="time limit on the executive's clock"),
    "times": Param(int, low=1, description="successes in a row"),
}


class Unbound:
    """A tree parameter with no value yet (validating a tree that has required ones)."""

    def __init__(self, name: str, param: Param) -> None:
        self.name = name
        self.param = param

    def __repr__(self) -> str:
        return f"${self.name}"


@dataclass(frozen=True)
class TreeParam:
    """A parameter a tree file declares."""

    name: str
    param: Param
    pos: Position


@dataclass
class NodeSpec:
    """One node, checked: its kind, label, settings or skill parameters, and children."""

    kind: str
    name: str
    pos: Position
    settings: dict[str, Any] = field(default_factory=dict)
    children: list[NodeSpec] = field(default_factory=list)
    remap: dict[str, str] = field(default_factory=dict)
    origin: str = ""  # the tree file the node was written in

    def walk(self) -> list[NodeSpec]:
        nodes = [self]
        for child in self.children:
            nodes.extend(child.walk())
        return nodes


@dataclass(frozen=True)
class TreeFile:
    """A loaded tree: its file, declared parameters, bound values and checked root."""

    name: str
    path: Path
    description: str
    params: Mapping[str, TreeParam]
    values: Mapping[str, Any]
    root: NodeSpec
    sha256: str
    includes: tuple[Path, ...] = ()


def readable(kind: str) -> str:
    """The default label of a node: its kind, readable ("open_gripper" -> "Open gripper")."""
    text = kind.replace("_", " ").strip()
    return text[:1].upper() + text[1:]
