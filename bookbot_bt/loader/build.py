"""Turning a checked `NodeSpec` tree into py_trees behaviours (never touching hardware)."""

from __future__ import annotations

from dataclasses import dataclass

import py_trees

from bookbot_bt.loader.decorators import ClockTimeout
from bookbot_bt.loader.spec import NodeSpec
from bookbot_bt.registry import Registry


@dataclass(frozen=True)
class BuiltNode:
    """A behaviour with the spec it came from and its id (its path of child indices)."""

    id: str
    behaviour: py_trees.behaviour.Behaviour
    spec: NodeSpec
    parent: str | None


def build(
    spec: NodeSpec, registry: Registry
) -> tuple[py_trees.behaviour.Behaviour, list[BuiltNode]]:
    """The behaviour tree of ``spec`` and its nodes in depth-first order."""
    index: list[BuiltNode] = []
    root = _build(spec, registry, "0", None, index)
    return root, index


def _build(
    spec: NodeSpec, registry: Registry, node_id: str, parent: str | None, index: list[BuiltNode]
) -> py_trees.behaviour.Behaviour:
    position = len(index)
    index.append(None)  # type: ignore[arg-type]  # placeholder, keeps depth-first order
    children = [
        _build(child, registry, f"{node_id}.{i}", node_id, index)
        for i, child in enumerate(spec.children)
    ]
    behaviour = _make(spec, registry, children)
    index[position] = BuiltNode(node_id, behaviour, spec, parent)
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
        return py_trees.decorators.Retry(name, children[0], num_failures=int(settings["attempts"]))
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
