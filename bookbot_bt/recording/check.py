"""Checking every field of every record, so that a replay never meets a wrong type.

Each check raises `RecordingError` naming where (``FILE:LINE`` or ``FILE: message N``)
and the field; none lets another exception out.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, TypeGuard

from bookbot_bt.recording.values import FORMAT, VERSION, RecordingError

STATUSES = ("SUCCESS", "FAILURE", "RUNNING", "INVALID")
RESULTS = ("SUCCESS", "FAILURE", "TIMEOUT", "INTERRUPTED", "INVALID")
TYPES = ("header", "tick", "halt", "end")


def record_type(where: str, record: Any) -> str:
    """The ``type`` of a record, checked."""
    if not isinstance(record, dict):
        raise RecordingError(f"{where}: expected a JSON object, got {_kind(record)}")
    kind = record.get("type")
    if kind not in TYPES:
        raise RecordingError(
            f"{where}: unknown record type {_short(kind)} (expected one of {', '.join(TYPES)})"
        )
    return str(kind)


def check_header(where: str, record: Any) -> dict[str, Any]:
    """The header, checked: format, version, tree, nodes (ids unique, parents before)."""
    if not isinstance(record, dict) or record.get("type") != "header":
        raise RecordingError(f"{where}: not a bookbot recording (no {FORMAT} header)")
    if record.get("format") != FORMAT:
        raise RecordingError(f"{where}: not a bookbot recording (no {FORMAT} header)")
    version = record.get("version")
    if not _is_int(version) or version < 1:
        raise RecordingError(
            f"{where}: version: expected a whole number >= 1, got {_short(version)}"
        )
    if version > VERSION:
        raise RecordingError(
            f"{where}: recording format version {version} is newer than this bookbot reads "
            f"({VERSION})"
        )
    _field(where, record, "tree", str)
    if not record["tree"]:
        raise RecordingError(f"{where}: tree: empty")
    for name in ("file", "sha256"):
        _optional(where, record, name, str)
    _optional(where, record, "parameters", dict)
    _optional(where, record, "versions", dict)
    if record.get("seed") is not None and not _is_int(record["seed"]):
        raise RecordingError(f"{where}: seed: expected a whole number or null")
    if "rate_hz" in record and not _is_number(record["rate_hz"]):
        raise RecordingError(f"{where}: rate_hz: expected a number")
    nodes = _field(where, record, "nodes", list)
    if not nodes:
        raise RecordingError(f"{where}: nodes: the recording has no nodes")
    seen: set[str] = set()
    for index, node in enumerate(nodes):
        _check_node(f"{where}: nodes[{index}]", node, seen, root=index == 0)
        seen.add(node["id"])
    return record


def _check_node(where: str, node: Any, seen: set[str], *, root: bool) -> None:
    if not isinstance(node, dict):
        raise RecordingError(f"{where}: expected an object, got {_kind(node)}")
    for name in ("id", "name", "kind"):
        _field(where, node, name, str)
    if node["id"] in seen:
        raise RecordingError(f"{where}: id {node['id']!r} appears twice")
    parent = node.get("parent")
    if root and parent is not None:
        raise RecordingError(f"{where}: the first node is the root and has no parent")
    if not root and (not isinstance(parent, str) or parent not in seen):
        raise RecordingError(f"{where}: parent {_short(parent)} is not an earlier node's id")
    _optional(where, node, "settings", dict)
    for name in ("file", "class", "category"):
        _optional(where, node, name, str)
    if "line" in node and not _is_int(node["line"]):
        raise RecordingError(f"{where}: line: expected a whole number")


def check_tick(where: str, record: dict[str, Any], ids: set[str], last: int) -> int:
    """A tick record, checked against the header's node ids; returns its tick number."""
    tick = _tick_number(where, record, last, "tick")
    if tick <= last:
        raise RecordingError(f"{where}: tick {tick} does not follow tick {last}")
    _clock(where, record)
    for index, change in enumerate(_optional(where, record, "changes", list) or []):
        at = f"{where}: changes[{index}]"
        if not isinstance(change, dict):
            raise RecordingError(f"{at}: expected an object, got {_kind(change)}")
        _known_id(at, change.get("id"), ids)
        if change.get("status") not in STATUSES:
            raise RecordingError(
                f"{at}: status: expected one of {', '.join(STATUSES)}, got "
                f"{_short(change.get('status'))}"
            )
    for node_id, message in (_optional(where, record, "feedback", dict) or {}).items():
        _known_id(f"{where}: feedback", node_id, ids)
        if not isinstance(message, str):
            raise RecordingError(f"{where}: feedback[{node_id!r}]: expected a string")
    _optional(where, record, "writes", dict)
    for index, node_id in enumerate(_optional(where, record, "visited", list) or []):
        _known_id(f"{where}: visited[{index}]", node_id, ids)
    return tick


def check_halt(where: str, record: dict[str, Any]) -> None:
    _tick_number(where, record, 0, "tick", low=0)
    _clock(where, record)
    _optional(where, record, "reason", str)
    running = _optional(where, record, "running", list) or []
    if not all(isinstance(name, str) for name in running):
        raise RecordingError(f"{where}: running: expected a list of skill names")


def check_end(where: str, record: dict[str, Any]) -> None:
    if record.get("result") not in RESULTS:
        raise RecordingError(
            f"{where}: result: expected one of {', '.join(RESULTS)}, got "
            f"{_short(record.get('result'))}"
        )
    _tick_number(where, record, 0, "ticks", low=0)
    if not _is_int(record.get("exit_code")):
        raise RecordingError(f"{where}: exit_code: expected a whole number")
    for name in ("clock_s", "wall_s"):
        if name in record and not _is_number(record[name]):
            raise RecordingError(f"{where}: {name}: expected a finite number")
    for name in ("reason", "summary", "tree"):
        _optional(where, record, name, str)
    _optional(where, record, "parameters", dict)


def _tick_number(where: str, record: Mapping[str, Any], last: int, name: str, low: int = 1) -> int:
    value = record.get(name)
    if not _is_int(value) or value < low:
        raise RecordingError(
            f"{where}: {name}: expected a whole number >= {low}, got {_short(value)}"
        )
    return int(value)


def _clock(where: str, record: Mapping[str, Any]) -> None:
    if not _is_number(record.get("clock_s")):
        raise RecordingError(
            f"{where}: clock_s: expected a finite number, got {_short(record.get('clock_s'))}"
        )


def _known_id(where: str, node_id: Any, ids: set[str]) -> None:
    if not isinstance(node_id, str) or node_id not in ids:
        raise RecordingError(f"{where}: id {_short(node_id)} is not a node of the header")


def _field(where: str, record: Mapping[str, Any], name: str, kind: type) -> Any:
    if name not in record:
        raise RecordingError(f"{where}: missing field {name!r}")
    value = record[name]
    if not isinstance(value, kind) or (isinstance(value, bool) and kind is not bool):
        raise RecordingError(f"{where}: {name}: expected {_names[kind]}, got {_kind(value)}")
    return value


def _optional(where: str, record: Mapping[str, Any], name: str, kind: type) -> Any:
    if name not in record or (record[name] is None and kind is not dict and kind is not list):
        return None
    return _field(where, record, name, kind)


def _is_int(value: Any) -> TypeGuard[int]:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    """A finite number of a size a clock can hold (not a bool, not a 5000-digit int)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value)) and abs(float(value)) < 1e15
    except OverflowError:
        return False


_names = {str: "a string", dict: "an object", list: "a list", int: "a whole number"}


def _kind(value: Any) -> str:
    return {
        type(None): "null",
        bool: "true/false",
        int: "a number",
        float: "a number",
        str: "a string",
        list: "a list",
        dict: "an object",
    }.get(type(value), type(value).__name__)


def _short(value: Any) -> str:
    try:
        text = repr(value)
    except (RecursionError, ValueError):  # very deep, or an int too long to print
        return f"<{_kind(value)}>"
    return text if len(text) <= 40 else text[:37] + "..."
