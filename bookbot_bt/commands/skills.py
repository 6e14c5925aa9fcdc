"""`bookbot skills [NAME]`: what the registry holds, with parameters and blackboard keys."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("skills", help="list the skills, or show one in full")
    parser.add_argument("name", nargs="?", metavar="NAME")
    parser.add_argument(
        "--markdown", action="store_true", help="the skill reference of docs/trees.md"
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.registry import load_registry
    from bookbot_bt.skillsdoc import describe_skill, list_skills, markdown_reference

    registry = load_registry()
    if args.markdown:
        print(markdown_reference(registry), end="")
        return 0
    if args.name is None:
        print(list_skills(registry))
        return 0
    if args.name not in registry:
        hint = registry.closest(args.name)
        more = f" (did you mean {', '.join(hint)}?)" if hint else ""
        print(f"bookbot: no skill {args.name!r}{more}", file=sys.stderr)
        return 2
    print(describe_skill(registry.spec(args.name)))
    return 0
