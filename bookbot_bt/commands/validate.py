"""`bookbot validate [NAME|PATH ...]`: check trees without touching any hardware."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "validate",
        help="check trees (every tree when none is named); exit 0 or 2",
        description="Check trees without touching any hardware: the YAML, every node kind, "
        "skill parameter and setting, subtree and blackboard key, with FILE:LINE:COLUMN for "
        "each problem. Names are looked up in BOOKBOT_TREES, then trees/; a path is read as "
        "it is. With no tree named, every tree found is checked. Exit status: 0 all load, "
        "2 any does not.",
    )
    parser.add_argument("trees", nargs="*", metavar="NAME|PATH")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.loader import TreeLoadError, available_trees, check_tree

    names = list(args.trees) or sorted(available_trees())
    if not names:
        print("bookbot: no trees found", file=sys.stderr)
        return 2
    failed = 0
    for name in names:
        try:
            tree = check_tree(name)
        except TreeLoadError as error:
            failed += 1
            print(error, file=sys.stderr)
            continue
        print(f"ok  {tree.name}  ({_shown(tree.path)})")
    if failed:
        print(f"{failed} of {len(names)} trees do not load", file=sys.stderr)
        return 2
    return 0


def _shown(path: Path) -> str:
    """A path relative to the working directory when it lies beneath it."""
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)
