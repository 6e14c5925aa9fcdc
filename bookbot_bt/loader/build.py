"""Turning a checked `NodeSpec` tree into py_trees behaviours (never touching hardware)."""

from __future__ import annotations

from dataclasses import dataclass

import py_trees

from bookbot_bt.halting import OnHalted
from bookbot_bt.loader.decorators import ClockTimeout, Guard, Retry, UntilFailure
from bookbot_bt.loader.spec import FOREVER, GUARD, ON_HALTED, NodeSpec
from bookbot_bt.registry import Registry


@dataclass(frozen=True)
class BuiltNode:
    """A behaviour with the spec it came from and its id (its path of child indices)."""

    id: str
    behaviour: py_trees.behaviour.Behaviour
    spec: NodeSpec
    parent: str | None
    hook: bool = False  # a node of an `on_halted` subtree (not ticked by its parent)


def build(
    spec: NodeSpec, registry: Registry
) -> tuple[py_trees.behaviour.Behaviour, list[BuiltNode]]:
    """The behaviour tree of ``spec`` and its nodes in depth-first order."""
    index: list[BuiltNode] = []
    root = _build(spec, registry, "0", None, index)
    return root, index


def _build(
    spec: NodeSpec,
    registry: Registry,
    node_id: str,
    parent: str | None,
    index: list[BuiltNode],
    hook: bool = False,
) -> py_trees.behaviour.Behaviour:
    position = len(index)
    index.append(None)  # type: ignore[arg-type]  # placeholder, keeps depth-first order
    children = [
        _build(child, registry, f"{node_id}.{i}", node_id, index, hook)
        for i, child in enumerate(spec.children)
    ]
    if spec.kind == ON_HALTED and spec.hook is not None:
        # The hook's nodes are indexed under the wrapper as "<id>.h", after its child.
        hook_root = _build(spec.hook, registry, f"{node_id}.h", node_id, index, True)
        behaviour: py_trees.behaviour.Behaviour = OnHalted(spec.name, children[0], hook_root)
    else:
        behaviour = _make(spec, registry, children)
    index[position] = BuiltNode(node_id, behaviour, spec, parent, hook)
    return behaviour


def _make(
    spec: NodeSpec, registry: Registry, children: list[py_trees.behaviour.Behaviour]
) -> py_trees.behaviour.Behaviour:
    kind, name, settings = spec.kind, spec.name, spec.settings
    if kind == "sequence":
        return py_trees.composites.Sequence(
            name, memory=bool(settings["memory"]), children=children
        )
    if kind in ("selector", "fallback"):
        return py_trees.composites.Selector(
            name, memory=bool(settings["memory"]), children=children
        )
    if kind == "parallel":
        policy: py_trees.common.ParallelPolicy.Base = (
            py_trees.common.ParallelPolicy.SuccessOnAll()
            if settings["policy"] == "all"
            else py_trees.common.ParallelPolicy.SuccessOnOne()
        )
        return py_trees.composites.Parallel(name, policy=policy, children=children)
    if kind == "retry":
        return Retry(name, children[0], num_failures=int(settings["attempts"]))
    if kind == "until_success":
        return Retry(name, children[0], num_failures=FOREVER)
    if kind == "until_failure":
        return UntilFailure(name, children[0])
    if kind == GUARD:
        return Guard(name, children[0], children[1])
    if kind == "timeout":
        return ClockTimeout(name, children[0], duration_s=float(settings["seconds"]))
    if kind == "repeat":
        return py_trees.decorators.Repeat(name, children[0], num_success=int(settings["times"]))
    if kind == "invert":
        return py_trees.decorators.Inverter(name, children[0])
    if kind == "force_success":
        return py_trees.decorators.FailureIsSuccess(name, children[0])
    if kind == "force_failure":
        return py_trees.decorators.SuccessIsFailure(name, children[0])
    skill_class = registry.skill_class(kind)
    return skill_class(name, params=settings, remap=spec.remap)
