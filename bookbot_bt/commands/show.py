"""`bookbot show NAME`: dump a tree as text or Graphviz, without any robot."""

from __future__ import annotations

import argparse
from typing import Any

FORMATS = ("ascii", "unicode", "dot", "svg", "png")


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "show",
        help="draw a tree (text, dot, svg, png)",
        description="Draw a tree without any robot: as text (unicode or ascii, the default "
        "unicode) on stdout, or as Graphviz (dot on stdout; svg and png to -o FILE or "
        "NAME.FORMAT, which need Graphviz's `dot`). --blackboard adds the keys each skill "
        "reads and writes. Exit status: 0 drawn, 1 Graphviz missing, 2 a tree that does not "
        "load.",
    )
    parser.add_argument("tree", metavar="NAME", help="tree name or path")
    parser.add_argument("--format", choices=FORMATS, default="unicode")
    parser.add_argument("-o", "--output", metavar="FILE", help="write here (svg/png: required)")
    parser.add_argument(
        "--blackboard", action="store_true", help="show the keys each skill reads and writes"
    )
    parser.add_argument(
        "--param", action="append", default=[], metavar="KEY=VALUE", help="a tree parameter"
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.commands.outputs import check_output_file
    from bookbot_bt.display import (
        blackboard_table,
        dot_graph,
        emit_graph,
        text_tree,
        write_text,
    )
    from bookbot_bt.loader import load_tree, parse_cli_params

    output = check_output_file(args.output) if args.output else None  # before any work
    params = parse_cli_params(args.tree, args.param)
    tree = load_tree(args.tree, params, allow_unbound=True)
    if args.format in ("ascii", "unicode"):
        text = text_tree(tree.root, unicode=args.format == "unicode")
        if args.blackboard:
            rows = [
                (node.behaviour.name, list(_keys(node, "reads")), list(_keys(node, "writes")))
                for node in tree.skills()
            ]
            text = text.rstrip("\n") + "\n\n" + blackboard_table(rows)
            given = [
                f"  {entry.key} ({entry.type_name}): {entry.description}"
                for entry in tree.file.blackboard.values()
            ]
            if given:
                text = text.rstrip("\n") + "\n\nGiven by the caller:\n" + "\n".join(given)
        write_text(text, output)
        return 0
    graph = dot_graph(tree.root, blackboard=args.blackboard)
    return emit_graph(graph, args.format, output, tree.name)


def _keys(node: Any, which: str) -> list[str]:
    spec = node.behaviour.spec
    declared = spec.reads if which == "reads" else spec.writes
    remap = getattr(node.behaviour, "remap", {})
    keys = [remap.get(key, key) for key in declared]
    client = node.behaviour.blackboard
    extra = client.read if which == "reads" else client.write
    keys.extend(sorted(k for k in extra if k not in declared))
    return keys
