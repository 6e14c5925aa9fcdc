"""The live tree on a terminal, drawn with `rich`: logs above it, folded to the screen.

`rich.live.Live` redraws the tree in place; log records go through the same console, so they
are printed above the tree instead of being erased by the next redraw. A tree taller than
the terminal is folded: the root, the running branch and the shallowest nodes stay, runs of
hidden nodes become one "… N more" line.
"""

from __future__ import annotations

import logging
import time
from typing import IO, Any

import py_trees
from rich.console import Console
from rich.file_proxy import FileProxy
from rich.live import Live
from rich.text import Text

SYMBOLS = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}
STYLES = {"SUCCESS": "green", "FAILURE": "bold red", "RUNNING": "cyan", "INVALID": "dim"}


def tree_rows(root: py_trees.behaviour.Behaviour) -> list[tuple[int, Any, bool]]:
    """(depth, behaviour, keep) depth-first; ``keep`` marks the root and the running path."""
    rows: list[tuple[int, Any, bool]] = []

    def visit(node: Any, depth: int) -> bool:
        index = len(rows)
        rows.append((depth, node, False))
        running = bool(node.status == py_trees.common.Status.RUNNING)
        for child in node.children:
            running = visit(child, depth + 1) or running
        rows[index] = (depth, node, running or depth == 0)
        return running

    visit(root, 0)
    return rows


def fold(rows: list[tuple[int, Any, bool]], budget: int) -> list[tuple[int, Any] | int]:
    """At most ``budget`` lines: kept rows, then the shallowest; an int is N hidden rows.

    When the kept rows alone do not fit, the root and the deepest lines (the running
    node's end of its path) are shown.
    """
    budget = max(budget, 1)
    shown = [keep for _, _, keep in rows]
    by_depth = sorted((depth, i) for i, (depth, _, keep) in enumerate(rows) if not keep)
    lines = _lines(rows, shown)
    for _, index in by_depth:
        shown[index] = True
        candidate = _lines(rows, shown)
        if len(candidate) > budget:
            break
        lines = candidate
    if len(lines) <= budget:
        return lines
    if budget < 3:
        return [*lines[: budget - 1], _hidden(lines[budget - 1 :])]
    # Even the root and the running path do not fit: the root, then the deepest lines.
    tail = lines[len(lines) - (budget - 2) :]
    return [lines[0], _hidden(lines[1 : len(lines) - len(tail)]), *tail]


def _hidden(lines: list[tuple[int, Any] | int]) -> int:
    return sum(line if isinstance(line, int) else 1 for line in lines)


def _lines(rows: list[tuple[int, Any, bool]], shown: list[bool]) -> list[tuple[int, Any] | int]:
    out: list[tuple[int, Any] | int] = []
    for (depth, node, _), visible in zip(rows, shown, strict=True):
        if visible:
            out.append((depth, node))
        elif out and isinstance(out[-1], int):
            out[-1] += 1
        else:
            out.append(1)
    return out


def render(root: py_trees.behaviour.Behaviour, header: str, height: int, width: int) -> Text:
    """The header and the tree with statuses and feedback, folded to ``height`` lines."""
    text = Text(no_wrap=True, overflow="ellipsis")
    text.append(header[:width] + "\n", style="bold")
    for line in fold(tree_rows(root), height - 1):
        if isinstance(line, int):
            text.append(f"… {line} more\n", style="dim")
            continue
        depth, node = line
        status = node.status.name
        row = Text("    " * depth)
        row.append(f"[{SYMBOLS.get(status, '?')}] ", style=STYLES.get(status, ""))
        row.append(node.name)
        if node.feedback_message:
            row.append(f" -- {node.feedback_message}", style="dim")
        row.truncate(width, overflow="ellipsis")
        text.append_text(row)
        text.append("\n")
    text.rstrip()
    return text


class LiveView:
    """Redraws the tree in place at most ``max_hz`` a second; logs are printed above it."""

    def __init__(
        self, root: py_trees.behaviour.Behaviour, stream: IO[str], max_hz: float = 10.0
    ) -> None:
        self.root = root
        self.console = Console(file=stream, force_terminal=True, highlight=False)
        self.period_s = 1.0 / max_hz
        self._last_draw = 0.0
        self._live = Live(
            Text(""),
            console=self.console,
            auto_refresh=False,
            redirect_stdout=False,
            redirect_stderr=False,
            vertical_overflow="crop",
        )
        self._handlers: list[tuple[logging.StreamHandler[Any], Any]] = []
        self._live.start()
        self._route_logs()

    def _route_logs(self) -> None:
        """Log handlers that write to a terminal now write through the live console."""
        for handler in logging.getLogger().handlers:
            if isinstance(handler, logging.StreamHandler) and not isinstance(
                handler, logging.FileHandler
            ):
                stream = handler.stream
                if getattr(stream, "isatty", lambda: False)():
                    self._handlers.append((handler, stream))
                    handler.setStream(FileProxy(self.console, stream))

    def update(self, header: str, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last_draw < self.period_s:
            return
        self._last_draw = now
        size = self.console.size
        self._live.update(render(self.root, header, size.height - 1, size.width), refresh=True)

    def close(self) -> None:
        for handler, stream in self._handlers:
            handler.flush()
            handler.setStream(stream)
        self._handlers.clear()
        self._live.stop()
