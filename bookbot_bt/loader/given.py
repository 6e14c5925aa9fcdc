"""A tree's `blackboard:` declaration: the keys it reads that its caller writes.

A tree used as a subtree often reads what its caller left on the blackboard (a recovery reads
the plan the attempt made). It says so at its top level::

    blackboard:
      /fetch/cause: {type: str, description: why the attempt failed}

Linted on its own, such a tree takes these keys as given; called as a `subtree`, the caller's
lint checks that something outside the subtree writes each of them (after `remap`), and warns
at the call when nothing does (`bookbot_bt.loader.rules`).
"""

from __future__ import annotations

from bookbot_bt.loader.problems import Problem
from bookbot_bt.loader.spec import NodeSpec, SubtreeCall, TreeKey
from bookbot_bt.loader.yamlpos import Node, Position
from bookbot_bt.registry import closest_names
from bookbot_bt.skills.spec import PARAM_TYPES

KEY_FIELDS = ("type", "description")
TYPE_NAMES = tuple(PARAM_TYPES.values())


def parse_blackboard(node: Node | None, problems: list[Problem]) -> dict[str, TreeKey]:
    """The ``blackboard:`` mapping of a tree file (``{/key: {type?, description}}``)."""
    declared: dict[str, TreeKey] = {}
    if node is None or (node.kind == "scalar" and node.value is None):
        return declared
    if not node.is_map:
        problems.append(
            Problem(
                node.pos,
                "`blackboard` must be a mapping of /key: {type, description}, "
                "the keys the caller writes",
            )
        )
        return declared
    for key_node, body in node.items:
        key = str(key_node.value)
        if not key.startswith("/") or len(key) < 2 or "//" in key or key.endswith("/"):
            problems.append(
                Problem(key_node.pos, f"blackboard key {key!r} must be absolute, like /fetch/cause")
            )
            continue
        if not body.is_map:
            problems.append(
                Problem(body.pos, f"blackboard key {key}: expected {{type: ..., description: ...}}")
            )
            continue
        fields = body.plain()
        bad = False
        for unknown in sorted(set(fields) - set(KEY_FIELDS)):
            where = body.key_node(unknown)
            hint = closest_names(unknown, list(KEY_FIELDS))
            also = f" (did you mean {hint[0]}?)" if hint else ""
            problems.append(
                Problem(
                    where.pos if where else body.pos,
                    f"blackboard key {key}: unknown field {unknown!r}{also} "
                    f"(expected {', '.join(KEY_FIELDS)})",
                )
            )
            bad = True
        type_name = fields.get("type", "any")
        if type_name not in TYPE_NAMES:
            where = body.get("type") or body
            problems.append(
                Problem(
                    where.pos,
                    f"blackboard key {key}: type must be one of {', '.join(TYPE_NAMES)}, "
                    f"got {type_name!r}",
                )
            )
            bad = True
        description = fields.get("description")
        if not isinstance(description, str) or not description.strip():
            where = body.get("description") or body
            problems.append(
                Problem(
                    where.pos,
                    f"blackboard key {key}: `description` must say what the caller leaves "
                    "there (a non-empty string)",
                )
            )
            bad = True
        if not bad:
            declared[key] = TreeKey(key, str(type_name), str(description), key_node.pos)
    return declared


def mark_call(root: NodeSpec, tree: str, pos: Position, declared: dict[str, TreeKey]) -> None:
    """Record on a subtree's root that the call at ``pos`` must provide ``declared``."""
    if declared:
        root.calls.append(
            SubtreeCall(
                tree=tree,
                pos=pos,
                inputs={key: key for key in declared},
                types={key: entry.type_name for key, entry in declared.items()},
            )
        )
