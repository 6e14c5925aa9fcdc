"""`bookbot replay FILE`: the timeline of a recording, or the tree as it stood at a tick."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

DESCRIPTION = """\
Read a run's recording (JSON lines or MCAP, told apart by the file's first bytes) and print
its timeline: every status change, feedback message and blackboard write, tick by tick, then
the result. With --at TICK, draw the tree as it stood after that tick instead (0 is before the
first tick), as text or Graphviz (dot, svg, png), coloured by status. Output files default to
TREE-tickN.FORMAT in the working directory. Exit status: 0 done, 1 Graphviz missing,
2 not a recording, a broken record (named by line) or a tick out of range."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "replay",
        help="print a recording's timeline or draw the tree at a tick",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("recording", metavar="FILE", help="a recording (.jsonl or .mcap)")
    parser.add_argument("--at", type=int, metavar="TICK", help="the tree as it stood after TICK")
    parser.add_argument(
        "--format",
        choices=("text", "dot", "svg", "png"),
        default=None,
        help="with --at: how to draw the tree (default text)",
    )
    parser.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.display import emit_graph, write_text
    from bookbot_bt.recording import RecordingError, default_output, read_recording
    from bookbot_bt.replay import check_tick, ghost_tree, timeline, tree_at_text

    if args.at is None and args.format not in (None, "text"):
        raise RecordingError(f"--format {args.format} draws one tick: give --at TICK")
    recording = read_recording(args.recording)
    for warning in recording.warnings:
        print(f"bookbot: warning: {warning}", file=sys.stderr)
    output = Path(args.output) if args.output else None
    if args.at is None:
        write_text(timeline(recording), output)
        return 0
    check_tick(recording, args.at)
    if args.format in (None, "text"):
        write_text(tree_at_text(recording, args.at), output)
        return 0
    graph = ghost_tree(recording, args.at).dot()
    if output is None and args.format != "dot":
        output = default_output(f"{recording.header['tree']}-tick{args.at}", f".{args.format}")
    return emit_graph(graph, args.format, output, "unused")
