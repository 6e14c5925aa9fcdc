"""Which blackboard keys a node reads and writes, and subtree `remap` applied to all of them.

A skill's keys are the ones its `SkillSpec` declares plus the ones its key parameters name
(`set`'s and `check`'s ``key``); a node's ``remap`` points any of them elsewhere. A subtree
call's ``remap: {/key/in/subtree: /key/of/caller}`` then rewrites the keys of every node of
that subtree: a key equal to a source, or beneath it (``/shelf`` covers ``/shelf/books``),
moves to the target. The keys a subtree beneath declares in its `blackboard:` (the ones its
caller writes) move the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import py_trees

from bookbot_bt.loader.spec import NodeSpec
from bookbot_bt.loader.yamlpos import Node, Position
from bookbot_bt.registry import Registry


@dataclass(frozen=True)
class NodeKeys:
    """A skill node's keys as declared -> as used (after remapping), by access."""

    reads: Mapping[str, str]
    writes: Mapping[str, str]


def absolute(key: str) -> str:
    return key if key.startswith("/") else f"/{key}"


def node_keys(spec: NodeSpec, registry: Registry) -> NodeKeys | None:
    """The keys of a skill node; None for composites and decorators."""
    if spec.kind not in registry:
        return None
    skill = registry.skill_class(spec.kind)
    reads = dict.fromkeys(skill.spec.reads)
    writes = dict.fromkeys(skill.spec.writes)
    access = getattr(skill, "key_access", py_trees.common.Access.READ)
    for pname in skill.spec.key_params:
        value = spec.settings.get(pname)
        if isinstance(value, str) and value:
            target = writes if access == py_trees.common.Access.WRITE else reads
            target[absolute(value)] = None
    return NodeKeys(
        {key: spec.remap.get(key, key) for key in reads},
        {key: spec.remap.get(key, key) for key in writes},
    )


def covers(source: str, key: str) -> bool:
    """Whether a remap of ``source`` moves ``key`` (the key itself or one beneath it)."""
    return key == source or key.startswith(source.rstrip("/") + "/")


def remapped(key: str, mapping: Mapping[str, str]) -> str:
    """``key`` under ``mapping``: an exact source first, else the longest source above it."""
    if key in mapping:
        return mapping[key]
    above = [source for source in mapping if covers(source, key)]
    if not above:
        return key
    source = max(above, key=len)
    return mapping[source].rstrip("/") + key[len(source.rstrip("/")) :]


def apply_subtree_remap(
    root: NodeSpec, node: Node, registry: Registry
) -> list[tuple[Position, str]]:
    """Rewrite the keys of every skill under ``root`` by the `remap` mapping ``node``."""
    if not node.is_map:
        return [(node.pos, "`remap` maps keys of the subtree to keys of the caller")]
    problems: list[tuple[Position, str]] = []
    mapping: dict[str, str] = {}
    skills = [(spec, node_keys(spec, registry)) for spec in root.walk()]
    calls = [call for spec in root.walk() for call in spec.calls]
    used = sorted(
        {key for _, keys in skills if keys for key in (*keys.reads.values(), *keys.writes.values())}
        | {key for call in calls for key in call.inputs.values()}
    )
    for key_node, target in node.items:
        source = str(key_node.value)
        if not source.startswith("/") or not isinstance(target.value, str):
            problems.append((key_node.pos, f"remap {source!r}: keys are absolute (`/a/b: /c/d`)"))
            continue
        if not target.value.startswith("/"):
            problems.append((target.pos, f"remap target {target.value!r} must be an absolute key"))
            continue
        if not any(covers(source, key) for key in used):
            problems.append(
                (
                    key_node.pos,
                    f"remap of {source!r}, which no node of it reads or writes "
                    f"(its keys: {', '.join(used) or 'none'})",
                )
            )
            continue
        mapping[source] = target.value
    for spec, keys in skills:
        if keys is None:
            continue
        for declared, used_key in (*keys.reads.items(), *keys.writes.items()):
            moved = remapped(used_key, mapping)
            if moved != used_key:
                spec.remap[declared] = moved
    for call in calls:  # the keys a subtree beneath declares its caller writes move alike
        for declared, used_key in call.inputs.items():
            call.inputs[declared] = remapped(used_key, mapping)
    return problems
