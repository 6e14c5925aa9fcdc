"""Watching a run tick by tick: status changes in order, visits, feedback, blackboard writes.

One `Observer` feeds the display (live view or change lines) and the sinks (a JSON-lines or
MCAP recording, the Foxglove live view). `open_sinks` opens them before anything moves.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, cast

import py_trees

from bookbot_bt.display import ChangeLog, is_terminal
from bookbot_bt.loader import LoadedTree
from bookbot_bt.recording import (
    FORMAT,
    VERSION,
    check_record_target,
    package_versions,
    record_format,
    to_json,
)
from bookbot_bt.recording.events import TickEvents, describe
from bookbot_bt.recording.sinks import ChannelSink, JsonlSink, Sink
from bookbot_bt.recording.streams import GuardedStream
from bookbot_bt.recording.taps import tap_camera

if TYPE_CHECKING:
    from bookbot_bt.runner import RunOptions, RunResult
    from bookbot_bt.terminal import LiveView

LOGGER = logging.getLogger("bookbot.runner")
_WRITES = {
    py_trees.blackboard.ActivityType.WRITE.value,
    py_trees.blackboard.ActivityType.INITIALISED.value,
}
#: Driver readings go to MCAP and Foxglove at most this often (clock seconds).
READINGS_PERIOD_S = 0.1


def open_sinks(tree: LoadedTree, config: Any, options: RunOptions) -> list[Sink]:
    """The recording (checked: never onto a file the run reads) and the live view, opened.

    Raises:
        RecordingError: a refused or unwritable recording path, a port in use.
    """
    sinks: list[Sink] = []
    try:
        if options.record:
            in_use = [("the tree file", tree.file.path)]
            in_use += [("a file the tree includes", path) for path in tree.file.includes]
            files = (
                ("the config file", "source"),
                ("the sensor file", "sensor_path"),
                ("the robot description", "robot_description_path"),
                ("the library map", "library_path"),
            )
            for role, name in files:
                value = getattr(config, name, None)
                if value and str(value) != "<default>":
                    in_use.append((role, Path(value)))
            target = check_record_target(
                options.record, in_use, force=getattr(options, "record_force", False)
            )
            if record_format(target) == "mcap":
                from bookbot_bt.recording.mcap_file import McapBackend

                sinks.append(ChannelSink(McapBackend(target), _sensor(config)))
            else:
                sinks.append(JsonlSink(target))
        port = getattr(options, "foxglove_port", None)
        if port is not None:
            from bookbot_bt.recording.live import LiveBackend

            host = getattr(options, "foxglove_host", "127.0.0.1")
            sinks.append(ChannelSink(LiveBackend(port, host), _sensor(config)))
    except Exception:
        for sink in sinks:
            sink.close()
        raise
    return sinks


def _live_view(root: py_trees.behaviour.Behaviour, stream: IO[str]) -> LiveView:
    from bookbot_bt.terminal import LiveView

    return LiveView(root, stream)


def _sensor(config: Any) -> Path | None:
    value = getattr(config, "sensor_path", None)
    return Path(value) if value else None


class Observer:
    """Compares the tree after each tick with the tick before and reports what changed."""

    def __init__(
        self,
        tree: LoadedTree,
        options: RunOptions,
        stream: IO[str] | None,
        seed: Any = None,
        *,
        sinks: list[Sink] | None = None,
        config: Any = None,
    ) -> None:
        self.tree = tree
        self.options = options
        self.stream = cast(IO[str], GuardedStream(stream))
        self._status = {node.id: "INVALID" for node in tree.nodes}
        self._feedback = {node.id: "" for node in tree.nodes}
        self._behaviours = {node.id: node.behaviour for node in tree.nodes}
        mode = options.display
        if mode == "auto":
            mode = "live" if is_terminal(self.stream) else "lines"
        self.live = _live_view(tree.root, self.stream) if mode == "live" else None
        self.lines = ChangeLog(self.stream) if mode == "lines" else None
        self.sinks = sinks if sinks is not None else open_sinks(tree, config, options)
        self.drivers: Any = None
        self._readings_s = -1.0
        self.events = TickEvents([(node.id, node.behaviour) for node in tree.nodes])
        py_trees.blackboard.Blackboard.enable_activity_stream(maximum_size=100_000)
        self._emit(self._header(seed))

    def tap(self, drivers: Any) -> Any:
        """The drivers the tree gets: the camera's frames also go to the sinks that want them."""
        self.drivers = drivers
        if drivers is None or not any(sink.wants_readings for sink in self.sinks):
            return drivers
        self.drivers = tap_camera(drivers, self._frame)
        return self.drivers

    def _frame(self, frame: Any) -> None:
        for sink in self.sinks:
            if sink.wants_readings:
                sink.frame(frame)

    def _emit(self, record: dict[str, Any]) -> None:
        for sink in self.sinks:
            try:
                sink.record(record)
            except OSError as error:  # a full disk: say so once, keep the robot safe
                LOGGER.error("recording: cannot write: %s", error)
                self.sinks.remove(sink)
                break

    def _header(self, seed: Any) -> dict[str, Any]:
        file = self.tree.file
        nodes = []
        for node in self.tree.nodes:
            cls, category = describe(node.behaviour)
            nodes.append(
                {
                    "id": node.id,
                    "name": node.behaviour.name,
                    "kind": node.spec.kind,
                    "parent": node.parent,
                    "file": node.spec.origin,
                    "line": node.spec.pos.line,
                    "settings": to_json(node.spec.settings),
                    "remap": dict(node.spec.remap),
                    "class": cls,
                    "category": category,
                }
            )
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
            "nodes": nodes,
        }

    def tick(self, tick: int, clock_s: float) -> None:
        events, visited = self.events.take()
        # The nodes' own order first, then anything changed behind the hooks' back.
        events += [(node.id, node.behaviour.status.name) for node in self.tree.nodes]
        changes: list[dict[str, str]] = []
        for node_id, status in events:
            old = self._status[node_id]
            if status == old:
                continue
            changes.append({"id": node_id, "status": status})
            self._status[node_id] = status
            if self.lines is not None:
                behaviour = self._behaviours[node_id]
                self.lines.change(
                    clock_s, tick, behaviour.name, old, status, behaviour.feedback_message
                )
        feedback = {}
        for node in self.tree.nodes:
            message = node.behaviour.feedback_message
            if message != self._feedback[node.id]:
                feedback[node.id] = message
                self._feedback[node.id] = message
        record: dict[str, Any] = {"type": "tick", "tick": tick, "clock_s": round(clock_s, 6)}
        if changes:
            record["changes"] = changes
        if feedback:
            record["feedback"] = feedback
        writes = self._writes()
        if writes:
            record["writes"] = writes
        record["visited"] = visited
        self._emit(record)
        self._readings(clock_s)
        if self.live is not None:
            self.live.update(f"{self.tree.name}  tick {tick}  clock {clock_s:.2f} s")

    def _readings(self, clock_s: float) -> None:
        if self.drivers is None or clock_s - self._readings_s < READINGS_PERIOD_S - 1e-9:
            return
        self._readings_s = clock_s
        for sink in self.sinks:
            if sink.wants_readings:
                sink.readings(clock_s, self.drivers)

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
        self._emit(
            {
                "type": "halt",
                "tick": tick,
                "clock_s": clock_s,
                "reason": reason,
                "running": running,
            }
        )

    def end(self, result: RunResult) -> None:
        self.events.detach()
        if self.live is not None:
            self.live.update(
                f"{self.tree.name}  tick {result.ticks}  clock {result.clock_s:.2f} s", True
            )
            self.live.close()
        self._emit({"type": "end", **result.as_json()})
        for sink in self.sinks:
            try:
                sink.close()
            except Exception as error:  # closing a file or a server: report, go on
                LOGGER.error("recording: while closing: %s", error)
        py_trees.blackboard.Blackboard.disable_activity_stream()
