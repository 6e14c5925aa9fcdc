"""The JSON-lines format: one JSON object per line, flushed as written (docs/recordings.md)."""

from __future__ import annotations

import json
import logging
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import IO, Any

from bookbot_bt.recording.check import (
    check_end,
    check_halt,
    check_header,
    check_tick,
    record_type,
)
from bookbot_bt.recording.model import Recording
from bookbot_bt.recording.values import RecordingError, to_json

LOGGER = logging.getLogger("bookbot.recording")
#: Deeper JSON than this is refused (a recording's own records are at most a few deep).
MAX_DEPTH = 64


class JsonlWriter:
    """Writes a recording line by line (flushed, so nothing is lost if the run dies)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self._file: IO[str] = self.path.open("w", encoding="utf-8")
        except OSError as error:
            raise RecordingError(
                f"{self.path}: cannot write the recording: {error.strerror}"
            ) from error

    def write(self, record: Mapping[str, Any]) -> None:
        self._file.write(json.dumps(to_json(record), separators=(",", ":")) + "\n")
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()


def read_jsonl(file: Path, data: bytes) -> Recording:
    """Check and read the JSON-lines recording ``data`` (the bytes of ``file``)."""
    lines = data.split(b"\n")
    partial = bool(lines) and lines[-1] != b""  # the last line has no newline: cut short?
    warnings: list[str] = []
    records: list[tuple[str, Any]] = []
    for number, raw in enumerate(lines, start=1):
        if not raw.strip():
            continue
        try:
            records.append((f"{file}:{number}", decode_json(f"{file}:{number}", raw)))
        except RecordingError as error:
            if partial and number == len(lines) and number > 1:
                warning = f"{file}:{number}: the last line is cut short (ignored): {error}"
                LOGGER.warning("%s", warning)
                warnings.append(warning)
                break
            raise
    if not records:
        raise RecordingError(f"{file}:1: not a bookbot recording (the file is empty)")
    return assemble(records, tuple(warnings))


def decode_json(where: str, raw: bytes) -> Any:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise RecordingError(f"{where}: not UTF-8 text (byte {error.start + 1})") from None
    try:
        value = json.loads(text)
    except RecursionError:
        raise RecordingError(f"{where}: JSON nested too deeply") from None
    except ValueError as error:  # JSONDecodeError, or an integer too long to convert
        message = error.msg if isinstance(error, json.JSONDecodeError) else str(error)
        raise RecordingError(f"{where}: not JSON: {message}") from None
    if _too_deep(value):
        raise RecordingError(f"{where}: JSON nested deeper than {MAX_DEPTH} levels")
    return value


def _too_deep(value: Any) -> bool:
    stack = [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if depth > MAX_DEPTH:
            return True
        if isinstance(item, dict):
            stack.extend((v, depth + 1) for v in item.values())
        elif isinstance(item, list):
            stack.extend((v, depth + 1) for v in item)
    return False


def assemble(records: list[tuple[str, Any]], warnings: tuple[str, ...] = ()) -> Recording:
    """A checked Recording from (where, record) pairs in order, the header first."""
    where, first = records[0]
    header = check_header(where, first)
    ids = {node["id"] for node in header["nodes"]}
    ticks: list[dict[str, Any]] = []
    halt: dict[str, Any] | None = None
    end: dict[str, Any] | None = None
    last = 0
    for where, record in records[1:]:
        kind = record_type(where, record)
        if end is not None:
            raise RecordingError(f"{where}: a {kind} record after the end record")
        if kind == "header":
            raise RecordingError(f"{where}: a second header")
        if kind == "tick":
            last = check_tick(where, record, ids, last)
            ticks.append(record)
        elif kind == "halt":
            check_halt(where, record)
            halt = record
        else:
            check_end(where, record)
            end = record
    return Recording(header, tuple(ticks), end, halt, tuple(header["nodes"]), warnings)


def iter_records(recording: Recording) -> Iterator[Mapping[str, Any]]:
    """The records of ``recording`` in file order (header, ticks, halt, end)."""
    yield recording.header
    yield from recording.ticks
    if recording.halt is not None:
        yield recording.halt
    if recording.end is not None:
        yield recording.end
