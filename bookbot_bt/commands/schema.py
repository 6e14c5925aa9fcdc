"""`bookbot schema`: the JSON Schema of tree files, generated from the registry."""

from __future__ import annotations

import argparse
import json
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("schema", help="print the JSON Schema of tree files")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.registry import load_registry
    from bookbot_bt.schema import tree_schema

    print(json.dumps(tree_schema(load_registry()), indent=2))
    return 0
