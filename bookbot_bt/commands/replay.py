"""`bookbot replay FILE`: the timeline of a recording, or the tree as it stood at a tick."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("replay", help="print a recording's timeline or draw a tick")
    parser.add_argument("recording", metavar="FILE")
    parser.add_argument("--at", type=int, metavar="TICK", help="the tree as it stood at TICK")
    parser.add_argument(
        "--format", choices=("text", "dot", "svg", "png"), default="text", help="with --at"
    )
    parser.add_argument("-o", "--output", metavar="FILE")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.display import emit_graph, write_text
    from bookbot_bt.record import read_recording
    from bookbot_bt.replay import ghost_tree, timeline, tree_at_text

    recording = read_recording(args.recording)
    if args.at is None:
        write_text(timeline(recording), Path(args.output) if args.output else None)
        return 0
    if args.format == "text":
        write_text(tree_at_text(recording, args.at), Path(args.output) if args.output else None)
        return 0
    graph = ghost_tree(recording, args.at)
    output = Path(args.output) if args.output else None
    return emit_graph(graph, args.format, output, f"{recording.header['tree']}-tick{args.at}")
