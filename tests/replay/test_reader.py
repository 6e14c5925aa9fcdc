"""The reader checks every field and says which line is wrong; a cut last line is forgiven."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import pytest

from bookbot_bt.recording import RecordingError, read_recording
from bookbot_bt.replay import ghost_tree, timeline, tree_at_text


def lines_of(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def write_lines(path: Path, records: list[Any]) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return path


def test_a_good_recording_reads(small_recording: Path) -> None:
    recording = read_recording(small_recording)
    assert recording.header["tree"] == "small" and recording.last_tick == 3
    assert recording.warnings == ()
    assert recording.ticks[0]["writes"] == {"/count": 3}
    assert "[*] Pause (wait)" in tree_at_text(recording, 2)


HEADER_CASES = [
    ("version", "abc", "1: version: expected a whole number >= 1, got 'abc'"),
    ("version", None, "1: version: expected a whole number >= 1, got None"),
    ("version", [2], "1: version: expected a whole number >= 1"),
    ("version", 99, "1: recording format version 99 is newer"),
    ("tree", None, "1: tree: expected a string, got null"),
    ("tree", 5, "1: tree: expected a string, got a number"),
    ("nodes", "x", "1: nodes: expected a list, got a string"),
    ("nodes", [], "1: nodes: the recording has no nodes"),
    ("nodes", [1], "1: nodes[0]: expected an object, got a number"),
    ("nodes", [{"id": "0", "name": "x"}], "1: nodes[0]: missing field 'kind'"),
    ("seed", "s", "1: seed: expected a whole number or null"),
]


@pytest.mark.parametrize(("key", "value", "message"), HEADER_CASES)
def test_a_wrong_header_field_is_named(
    small_recording: Path, key: str, value: Any, message: str
) -> None:
    records = lines_of(small_recording)
    records[0][key] = value
    with pytest.raises(RecordingError, match=message.replace("[", r"\[")) as caught:
        read_recording(write_lines(small_recording, records))
    assert str(small_recording) in str(caught.value)


def test_a_missing_tree_is_named(small_recording: Path) -> None:
    records = lines_of(small_recording)
    del records[0]["tree"]
    with pytest.raises(RecordingError, match=r":1: missing field 'tree'"):
        read_recording(write_lines(small_recording, records))


def test_a_node_whose_parent_is_unknown(small_recording: Path) -> None:
    records = lines_of(small_recording)
    records[0]["nodes"][1]["parent"] = "7.7"
    with pytest.raises(RecordingError, match=r"nodes\[1\]: parent '7.7' is not an earlier"):
        read_recording(write_lines(small_recording, records))


TICK_CASES: list[tuple[str, Any, str]] = [
    ("tick", None, "2: tick: expected a whole number >= 1, got None"),
    ("tick", "1", "2: tick: expected a whole number >= 1, got '1'"),
    ("clock_s", "now", "2: clock_s: expected a finite number"),
    ("changes", {"0": "RUNNING"}, "2: changes: expected a list, got an object"),
    ("changes", [{"id": "9", "status": "RUNNING"}], r"2: changes\[0\]: id '9' is not a node"),
    ("changes", [{"id": "0", "status": "DONE"}], r"2: changes\[0\]: status: expected one of"),
    ("changes", ["0"], r"2: changes\[0\]: expected an object, got a string"),
    ("feedback", {"0": 3}, r"2: feedback\['0'\]: expected a string"),
    ("visited", ["x"], r"2: visited\[0\]: id 'x' is not a node"),
]


@pytest.mark.parametrize(("key", "value", "message"), TICK_CASES)
def test_a_wrong_tick_field_is_named(
    small_recording: Path, key: str, value: Any, message: str
) -> None:
    records = lines_of(small_recording)
    records[1][key] = value
    with pytest.raises(RecordingError, match=message):
        read_recording(write_lines(small_recording, records))


def test_a_missing_tick_number(small_recording: Path) -> None:
    records = lines_of(small_recording)
    del records[2]["tick"]
    with pytest.raises(RecordingError, match=r":3: tick: expected a whole number"):
        read_recording(write_lines(small_recording, records))


def test_ticks_go_forward(small_recording: Path) -> None:
    records = lines_of(small_recording)
    records[2]["tick"] = 1
    with pytest.raises(RecordingError, match=r":3: tick 1 does not follow tick 1"):
        read_recording(write_lines(small_recording, records))


def test_deep_json_is_refused_with_its_line(small_recording: Path) -> None:
    text = small_recording.read_text()
    small_recording.write_text(text + "[" * 100_000 + "]" * 100_000 + "\n")
    with pytest.raises(RecordingError, match=r":6: JSON nested too deeply"):
        read_recording(small_recording)
    small_recording.write_text(
        text.replace('"writes":{', '"writes":{"d":' + "[" * 80 + "]" * 80 + ",", 1)
    )
    with pytest.raises(RecordingError, match=r":2: JSON nested deeper than 64 levels"):
        read_recording(small_recording)


def test_a_partial_last_line_is_forgiven_with_a_warning(
    small_recording: Path, caplog: pytest.LogCaptureFixture
) -> None:
    text = small_recording.read_text()
    cut = text[: text.rindex('{"type":"end"') + 25]  # killed while writing the end line
    small_recording.write_text(cut)
    with caplog.at_level(logging.WARNING):
        recording = read_recording(small_recording)
    assert recording.end is None and recording.last_tick == 3
    assert len(recording.warnings) == 1
    assert ":5: the last line is cut short" in recording.warnings[0]
    assert "the last line is cut short" in caplog.text
    assert "(the recording has no end: the run did not finish)" in timeline(recording)


def test_a_broken_line_that_is_not_last_is_an_error(small_recording: Path) -> None:
    lines = small_recording.read_text().splitlines(keepends=True)
    lines[2] = lines[2][:20] + "\n"
    small_recording.write_text("".join(lines))
    with pytest.raises(RecordingError, match=r":3: not JSON"):
        read_recording(small_recording)


def test_not_utf8_names_the_line(small_recording: Path) -> None:
    data = small_recording.read_bytes().split(b"\n")
    data[1] = data[1][:10] + b"\xff\xfe" + data[1][10:]
    small_recording.write_bytes(b"\n".join(data))
    with pytest.raises(RecordingError, match=r":2: not UTF-8 text \(byte 11\)"):
        read_recording(small_recording)


def test_records_after_the_end_and_unknown_types(small_recording: Path) -> None:
    records = lines_of(small_recording)
    with pytest.raises(RecordingError, match=r":6: a tick record after the end record"):
        read_recording(write_lines(small_recording, [*records, records[1]]))
    records[1]["type"] = "tock"
    with pytest.raises(RecordingError, match=r":2: unknown record type 'tock'"):
        read_recording(write_lines(small_recording, records))


def test_a_version_1_recording_still_replays(small_recording: Path) -> None:
    records = lines_of(small_recording)
    records[0]["version"] = 1
    for node in records[0]["nodes"]:
        for key in ("settings", "remap", "class", "category"):
            del node[key]
    for record in records[1:]:
        record.pop("visited", None)
    recording = read_recording(write_lines(small_recording, records))
    ghost = ghost_tree(recording, 2)
    assert ghost.visited is None and "Pause" in ghost.text()
    assert "[*] Pause (wait)" in tree_at_text(recording, 2)
