"""The tree linter: trees that load but will not do what they seem to say.

Each finding has a place (`FILE:LINE:COLUMN`), a rule id, a message and a one-line fix.
Warnings are reported by `bookbot validate` (errors with ``--strict``); a finding of
severity "error" (a `check` that can never hold for the type its key is written with)
stops loading like any other problem. The rules live in `bookbot_bt.loader.rules`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from bookbot_bt.loader.spec import TreeFile
from bookbot_bt.loader.yamlpos import Position
from bookbot_bt.registry import Registry

#: Rule id -> what it finds (docs/trees.md, "What the linter warns of").
RULES = {
    "reactive-running": "a node that stays RUNNING across ticks, ahead of others in a "
    "reactive composite",
    "unwritten-key": "a blackboard key read that no node writes and no caller gives (or a "
    "subtree call whose `blackboard:` keys the caller does not write)",
    "unreachable": "a branch that can never run",
    "timeout-too-short": "a timeout shorter than its child's own minimum",
    "retry-forever": "a retry for ever (attempts -1, until_success) with no timeout around it",
    "key-type": "a subtree's `blackboard:` key that its caller writes with another type",
    "check-type": "a check whose value has another type than the key is written with",
}


@dataclass(frozen=True)
class Finding:
    """One finding of the linter."""

    pos: Position
    rule: str
    message: str
    fix: str
    severity: str = "warning"  # or "error"

    def __str__(self) -> str:
        return f"{self.pos}: {self.severity}: {self.message} [{self.rule}]\n    fix: {self.fix}"


def lint_tree(
    tree: TreeFile,
    registry: Registry,
    *,
    given_keys: Iterable[str] = (),
    ignore: Iterable[str] = (),
) -> list[Finding]:
    """Every finding in ``tree`` (subtrees included), in file order.

    Args:
        given_keys: blackboard keys the caller sets before the first tick (besides the ones
            the tree declares in its `blackboard:`).
        ignore: rule ids not to report.
    """
    from bookbot_bt.loader import rules

    skipped = set(ignore)
    findings = [
        finding
        for finding in rules.run_rules(
            tree.root, registry, frozenset((*given_keys, *tree.blackboard))
        )
        if finding.rule not in skipped
    ]
    unique = dict.fromkeys(findings)  # a subtree used twice is linted once per use
    return sorted(unique, key=lambda f: (f.pos.file, f.pos.line, f.pos.column, f.rule))
