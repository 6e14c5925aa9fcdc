"""How a run shows itself: a live tree on a terminal (terminal.py), one line per change
elsewhere.

Also the dumps of `bookbot show`: text trees and Graphviz through py_trees' display module.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

import py_trees

from bookbot_bt.errors import BookbotError

STATUS_COLOURS = {
    "SUCCESS": "palegreen",
    "FAILURE": "lightcoral",
    "RUNNING": "lightskyblue",
    "INVALID": "white",
}


class ChangeLog:
    """Writes one line per node status change (for logs, pipes and CI)."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def change(
        self, clock_s: float, tick: int, name: str, old: str, new: str, feedback: str
    ) -> None:
        detail = f"  ({feedback})" if feedback else ""
        self.stream.write(f"[{clock_s:8.2f} s tick {tick:5d}] {name}: {old} -> {new}{detail}\n")
        self.stream.flush()


def is_terminal(stream: IO[str]) -> bool:
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


def text_tree(root: py_trees.behaviour.Behaviour, unicode: bool) -> str:
    """The tree as text (py_trees' own drawing)."""
    if unicode:
        return str(py_trees.display.unicode_tree(root))
    return str(py_trees.display.ascii_tree(root))


def blackboard_table(rows: list[tuple[str, list[str], list[str]]]) -> str:
    """Which keys each skill reads and writes, as a text table."""
    lines = ["Blackboard keys:"]
    for name, reads, writes in rows:
        if not reads and not writes:
            continue
        lines.append(f"  {name}")
        lines.extend(f"      reads  {key}" for key in reads)
        lines.extend(f"      writes {key}" for key in writes)
    return "\n".join(lines)


def dot_graph(
    root: py_trees.behaviour.Behaviour,
    *,
    blackboard: bool = False,
    statuses: Mapping[str, str] | None = None,
) -> Any:
    """A pydot graph of the tree; ``statuses`` (behaviour id -> status) colours the nodes."""
    graph = py_trees.display.dot_tree(root, with_blackboard_variables=blackboard)
    if statuses:
        names = _dot_names(root)
        by_name = {names[bid]: status for bid, status in statuses.items() if bid in names}
        for node in graph.get_nodes():
            status = by_name.get(node.get_name().strip('"'))
            if status is not None:
                node.set("fillcolor", STATUS_COLOURS.get(status, "white"))
                node.set("style", "filled")
    return graph


def _dot_names(root: py_trees.behaviour.Behaviour) -> dict[str, str]:
    """Behaviour id -> node name in `py_trees.display.dot_tree` (which appends "*" to repeats)."""
    names = {str(root.id): root.name}

    def visit(parent: py_trees.behaviour.Behaviour) -> None:
        for child in parent.children:
            name = child.name
            while name in names.values():
                name += "*"
            names[str(child.id)] = name
            if child.children:
                visit(child)

    visit(root)
    return names


def write_graph(graph: Any, fmt: str, output: Path) -> Path:
    """Write ``graph`` as dot, svg or png; svg/png need Graphviz's `dot` program.

    Raises:
        BookbotError: when `dot` is missing (after writing the .dot file beside ``output``).
    """
    if fmt == "dot":
        output.write_text(graph.to_string())
        return output
    if shutil.which("dot") is None:
        dot_file = output.with_suffix(".dot")
        dot_file.write_text(graph.to_string())
        raise GraphvizMissing(
            f"{fmt} needs Graphviz's `dot` program, which is not installed "
            f"(Debian/Ubuntu: apt-get install graphviz); wrote {dot_file} instead"
        )
    data = graph.create(format=fmt, prog="dot")
    output.write_bytes(data)
    return output


def emit_graph(graph: Any, fmt: str, output: Path | None, default_stem: str) -> int:
    """The end of a dump command: dot to stdout, or a file; returns the exit status."""
    if fmt == "dot" and output is None:
        sys.stdout.write(graph.to_string())
        return 0
    try:
        written = write_graph(graph, fmt, output or Path(f"{default_stem}.{fmt}"))
    except GraphvizMissing as error:
        print(f"bookbot: {error}", file=sys.stderr)
        return 1
    print(f"wrote {written}")
    return 0


class GraphvizMissing(BookbotError):
    """Graphviz's `dot` program is needed for svg/png and is not installed."""


def write_text(text: str, output: Path | None) -> None:
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    else:
        output.write_text(text if text.endswith("\n") else text + "\n")
