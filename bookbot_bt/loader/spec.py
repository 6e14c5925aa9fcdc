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
    "until_success": None,
    "until_failure": None,
}
#: A decorator whose setting is a node: `guard: {while: CONDITION, child: NODE}`.
GUARD = "guard"
SUBTREE = "subtree"
#: The kind of the node `on_halted:` wraps around the node that carries it.
ON_HALTED = "on_halted"
NODE_KINDS = (*COMPOSITES, *DECORATORS, GUARD, SUBTREE)
#: Keys every node may carry besides its own: its label and its clean-up hook.
GENERIC_KEYS = ("name", ON_HALTED)
#: A count of -1 means for ever (`retry: {attempts: -1}`, `repeat: {times: -1}`).
FOREVER = -1

#: The settings of decorators, as parameters (so that `$p` values are checked alike).
DECORATOR_PARAMS: dict[str, Param] = {
    "attempts": Param(int, low=-1, description="attempts in all, -1 for ever"),
    "seconds": Param(float, unit="s", low=0.0, description="time limit on the executive's clock"),
    "times": Param(int, low=-1, description="successes in a row, -1 for ever"),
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


@dataclass(frozen=True)
class TreeKey:
    """A blackboard key a tree file declares in `blackboard:`: its caller writes it."""

    key: str
    type_name: str  # one of the parameter types, "any" when not given
    description: str
    pos: Position


@dataclass(frozen=True)
class SubtreeCall:
    """Where a `subtree` call includes a tree that declares keys its caller writes.

    Attributes:
        tree: the included tree's name.
        pos: the call (`subtree:` in the caller's file).
        inputs: each declared key -> the key it is once remaps are applied.
        types: each declared key -> its declared type name.
    """

    tree: str
    pos: Position
    inputs: dict[str, str]
    types: Mapping[str, str]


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
    hook: NodeSpec | None = None  # the `on_halted` subtree (kind ON_HALTED only)
    #: The subtree calls whose root this node is, innermost first (their declared keys).
    calls: list[SubtreeCall] = field(default_factory=list)

    def walk(self) -> list[NodeSpec]:
        """This node and every node beneath it, hooks included, depth first."""
        nodes = [self]
        for child in self.children:
            nodes.extend(child.walk())
        if self.hook is not None:
            nodes.extend(self.hook.walk())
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
    #: The keys its caller writes (`blackboard:`), by key.
    blackboard: Mapping[str, TreeKey] = field(default_factory=dict)


def readable(kind: str) -> str:
    """The default label of a node: its kind, readable ("open_gripper" -> "Open gripper")."""
    text = kind.replace("_", " ").strip()
    return text[:1].upper() + text[1:]
