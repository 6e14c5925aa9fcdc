"""Watching a run tick by tick: status changes, feedback, blackboard writes.

One `Observer` feeds the display (live view or change lines) and the recorder.
"""

from __future__ import annotations

import logging
from typing import IO, TYPE_CHECKING, Any

import py_trees

from bookbot_bt.display import ChangeLog, LiveView, is_terminal
from bookbot_bt.loader import LoadedTree
from bookbot_bt.record import FORMAT, VERSION, Recorder, package_versions

if TYPE_CHECKING:
    from bookbot_bt.runner import RunOptions, RunResult

LOGGER = logging.getLogger("bookbot.runner")
_WRITES = {
    py_trees.blackboard.ActivityType.WRITE.value,
    py_trees.blackboard.ActivityType.INITIALISED.value,
}


class Observer:
    """Compares the tree after each tick with the tick before and reports what changed."""

    def __init__(
        self, tree: LoadedTree, options: RunOptions, stream: IO[str], seed: Any = None
    ) -> None:
        self.tree = tree
        self.options = options
        self.stream = stream
        self._status = {node.id: "INVALID" for node in tree.nodes}
        self._feedback = {node.id: "" for node in tree.nodes}
        mode = options.display
        if mode == "auto":
            mode = "live" if is_terminal(stream) else "lines"
        self.live = LiveView(tree.root, stream) if mode == "live" else None
        self.lines = ChangeLog(stream) if mode == "lines" else None
        self.recorder = Recorder(options.record) if options.record else None
        py_trees.blackboard.Blackboard.enable_activity_stream(maximum_size=100_000)
        if self.recorder is not None:
            self.recorder.write(self._header(seed))

    def _header(self, seed: Any) -> dict[str, Any]:
        file = self.tree.file
        return {
            "type": "header",
            "format": FORMAT,
            "version": VERSION,
            "tree": file.name,
            "file": str(file.path),
            "sha256": file.sha256,
            "parameters": dict(file.values),
            "seed": seed,
            "rate_hz": self.options.rate_hz,
            "versions": package_versions(),
            "nodes": [
                {
                    "id": node.id,
                    "name": node.behaviour.name,
                    "kind": node.spec.kind,
                    "parent": node.parent,
                    "file": node.spec.origin,
                    "line": node.spec.pos.line,
                }
                for node in self.tree.nodes
            ],
        }

    def tick(self, tick: int, clock_s: float) -> None:
        changes, feedback = [], {}
        for node in self.tree.nodes:
            behaviour = node.behaviour
            status = behaviour.status.name
            if status != self._status[node.id]:
                changes.append({"id": node.id, "status": status})
                if self.lines is not None:
                    self.lines.change(
                        clock_s,
                        tick,
                        behaviour.name,
                        self._status[node.id],
                        status,
                        behaviour.feedback_message,
                    )
                self._status[node.id] = status
            if behaviour.feedback_message != self._feedback[node.id]:
                feedback[node.id] = behaviour.feedback_message
                self._feedback[node.id] = behaviour.feedback_message
        writes = self._writes()
        if self.recorder is not None and (changes or feedback or writes):
            record: dict[str, Any] = {"type": "tick", "tick": tick, "clock_s": round(clock_s, 6)}
            if changes:
                record["changes"] = changes
            if feedback:
                record["feedback"] = feedback
            if writes:
                record["writes"] = writes
            self.recorder.write(record)
        if self.live is not None:
            self.live.update(f"{self.tree.name}  tick {tick}  clock {clock_s:.2f} s")

    def _writes(self) -> dict[str, Any]:
        stream = py_trees.blackboard.Blackboard.activity_stream
        if stream is None:
            return {}
        writes = {
            item.key: item.current_value for item in stream.data if item.activity_type in _WRITES
        }
        stream.clear()
        return writes

    def halt(self, clock_s: float, tick: int, reason: str) -> None:
        """The tree is about to be stopped from outside: say which skills were running."""
        running = [
            node.behaviour.name
            for node in self.tree.skills()
            if node.behaviour.status == py_trees.common.Status.RUNNING
        ]
        LOGGER.warning("halting the tree (%s); terminating: %s", reason, ", ".join(running) or "-")
        if self.recorder is not None:
            self.recorder.write(
                {
                    "type": "halt",
                    "tick": tick,
                    "clock_s": clock_s,
                    "reason": reason,
                    "running": running,
                }
            )

    def end(self, result: RunResult) -> None:
        if self.live is not None:
            self.live.update(
                f"{self.tree.name}  tick {result.ticks}  clock {result.clock_s:.2f} s", True
            )
        if self.recorder is not None:
            self.recorder.write({"type": "end", **result.as_json()})
            self.recorder.close()
        py_trees.blackboard.Blackboard.disable_activity_stream()
