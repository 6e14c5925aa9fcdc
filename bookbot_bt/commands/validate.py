"""`bookbot validate [NAME|PATH ...]`: check trees without touching any hardware, and lint them."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "validate",
        help="check and lint trees (every tree when none is named); exit 0 or 2",
        description="Load each tree as `bookbot run` would (every problem reported as "
        "FILE:LINE:COLUMN, exit 2), then lint it: warnings of trees that load but will not "
        "do what they seem to say, each with a rule id and a one-line fix. Rules: "
        "reactive-running, unwritten-key, key-type, unreachable, timeout-too-short, retry-forever "
        "(docs/trees.md). Exit 0 when every tree loads (and, with --strict, has no warning).",
    )
    parser.add_argument("trees", nargs="*", metavar="NAME|PATH")
    parser.add_argument(
        "--strict", action="store_true", help="warnings are errors (exit 2 when there are any)"
    )
    parser.add_argument(
        "--ignore",
        action="append",
        default=[],
        metavar="RULE",
        help="a rule not to report (repeatable)",
    )
    parser.add_argument(
        "--key",
        action="append",
        default=[],
        metavar="/KEY",
        help="a blackboard key the caller sets before the run (repeatable)",
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.loader import TreeLoadError, available_trees, check_tree
    from bookbot_bt.loader.lint import RULES, lint_tree
    from bookbot_bt.loader.yamlpos import Position
    from bookbot_bt.registry import load_registry

    unknown = [rule for rule in args.ignore if rule not in RULES]
    if unknown:
        print(
            f"bookbot: no lint rule {', '.join(unknown)} (rules: {', '.join(RULES)})",
            file=sys.stderr,
        )
        return 2
    names = list(args.trees) or sorted(available_trees())
    if not names:
        print("bookbot: no trees found", file=sys.stderr)
        return 2
    registry = load_registry()
    failed = warned = 0
    for name in names:
        try:
            tree = check_tree(name, registry=registry)
        except TreeLoadError as error:
            failed += 1
            print(error, file=sys.stderr)
            continue
        findings = lint_tree(tree, registry, given_keys=args.key, ignore=args.ignore)
        for finding in findings:
            shown = Position(_shown(Path(finding.pos.file)), finding.pos.line, finding.pos.column)
            print(replace(finding, pos=shown), file=sys.stderr)
        warned += bool(findings)
        count = f", {len(findings)} warning{'s' if len(findings) != 1 else ''}" if findings else ""
        print(f"ok  {tree.name}  ({_shown(tree.path)}){count}")
    if failed:
        print(f"{failed} of {len(names)} trees do not load", file=sys.stderr)
        return 2
    if warned and args.strict:
        print(f"{warned} of {len(names)} trees have warnings (--strict)", file=sys.stderr)
        return 2
    return 0


def _shown(path: Path) -> str:
    """A path relative to the working directory when it lies beneath it."""
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)
