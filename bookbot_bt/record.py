"""Run recordings: a versioned JSON-lines log of a run (docs/recordings.md).

Line 1 is the header (tree, its file's hash, parameters, seed, package versions, the nodes);
then one ``tick`` line per tick that changed something (statuses, feedback, blackboard
writes, with clock time); a ``halt`` line when the tree was stopped from outside; last an
``end`` line with the result. Values are made JSON-safe; large arrays are summarised by
shape and dtype.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import IO, Any

from bookbot_bt.errors import BookbotError

FORMAT = "bookbot-recording"
VERSION = 1
#: Arrays with more elements than this are written as {shape, dtype, min, max}.
MAX_ARRAY_ELEMENTS = 16
PACKAGES = (
    "bookbot-bt",
    "py_trees",
    "numpy",
    "opencv-python-headless",
    "pin",
    "pyserial",
    "PyYAML",
)


class RecordingError(BookbotError):
    """A recording cannot be read: not one, a newer version, or a broken line."""


def package_versions() -> dict[str, str]:
    """Installed versions of the packages a run depends on."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def to_json(value: Any, depth: int = 0) -> Any:
    """A JSON-safe copy of ``value``; arrays over MAX_ARRAY_ELEMENTS are summarised."""
    if depth > 8:
        return repr(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, enum.Enum):
        return value.name
    shape = getattr(value, "shape", None)
    dtype = getattr(value, "dtype", None)
    if shape is not None and dtype is not None and hasattr(value, "tolist"):
        size = int(getattr(value, "size", 0))
        if size <= MAX_ARRAY_ELEMENTS:
            return to_json(value.tolist(), depth + 1)
        summary: dict[str, Any] = {"array": list(shape), "dtype": str(dtype)}
        if dtype.kind in "biuf" and size:
            summary["min"] = float(value.min())
            summary["max"] = float(value.max())
        return summary
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
        return {"type": type(value).__name__, **to_json(fields, depth + 1)}
    if isinstance(value, Mapping):
        return {str(key): to_json(item, depth + 1) for key, item in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        items = list(value)
        if len(items) > 200:
            return {"list": len(items), "first": [to_json(v, depth + 1) for v in items[:3]]}
        return [to_json(item, depth + 1) for item in items]
    return repr(value)


class Recorder:
    """Writes a recording line by line (flushed, so nothing is lost if the run dies)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self._file: IO[str] = self.path.open("w", encoding="utf-8")
        except OSError as error:
            raise BookbotError(
                f"{self.path}: cannot write the recording: {error.strerror}"
            ) from error

    def write(self, record: Mapping[str, Any]) -> None:
        self._file.write(json.dumps(to_json(record), separators=(",", ":")) + "\n")
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()


@dataclass(frozen=True)
class Recording:
    """A recording read back: header, tick records, halt record and end record."""

    header: Mapping[str, Any]
    ticks: tuple[Mapping[str, Any], ...]
    end: Mapping[str, Any] | None
    halt: Mapping[str, Any] | None = None
    nodes: tuple[Mapping[str, Any], ...] = field(default=())

    def statuses_at(self, tick: int) -> dict[str, str]:
        """Each node's status as it stood after ``tick``."""
        statuses = {node["id"]: "INVALID" for node in self.nodes}
        for record in self.ticks:
            if record["tick"] > tick:
                break
            for change in record.get("changes", []):
                statuses[change["id"]] = change["status"]
        return statuses

    def feedback_at(self, tick: int) -> dict[str, str]:
        """Each node's last feedback message up to ``tick``."""
        feedback: dict[str, str] = {}
        for record in self.ticks:
            if record["tick"] > tick:
                break
            feedback.update(record.get("feedback", {}))
        return feedback


def read_recording(path: str | Path) -> Recording:
    """Read and check a recording file."""
    file = Path(path)
    try:
        lines = file.read_text(encoding="utf-8").splitlines()
    except OSError as error:
        raise RecordingError(f"{file}: cannot read: {error.strerror}") from error
    records = list(_parse_lines(file, lines))
    if not records or records[0].get("type") != "header" or records[0].get("format") != FORMAT:
        raise RecordingError(f"{file}:1: not a bookbot recording (no {FORMAT} header)")
    header = records[0]
    if int(header.get("version", 0)) > VERSION:
        raise RecordingError(
            f"{file}:1: recording format version {header['version']} is newer than this "
            f"bookbot reads ({VERSION})"
        )
    ticks = tuple(r for r in records[1:] if r.get("type") == "tick")
    end = next((r for r in records if r.get("type") == "end"), None)
    halt = next((r for r in records if r.get("type") == "halt"), None)
    return Recording(header, ticks, end, halt, tuple(header.get("nodes", ())))


def _parse_lines(file: Path, lines: list[str]) -> Iterator[dict[str, Any]]:
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as error:
            raise RecordingError(f"{file}:{number}: not JSON: {error.msg}") from error
        if not isinstance(record, dict):
            raise RecordingError(f"{file}:{number}: expected a JSON object")
        yield record
