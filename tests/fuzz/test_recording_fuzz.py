"""Fuzzing the recording reader: whatever the bytes, a Recording or a RecordingError.

Random bytes, random JSON lines, and real recordings with fields replaced, lines cut,
dropped, swapped or duplicated. The replay's drawings of whatever reads are exercised too.
Each example must finish within 2 s; the whole suite within 200 MB of Python allocations.
"""

from __future__ import annotations

import json
import tracemalloc
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bookbot_bt.recording import RecordingError, read_recording
from bookbot_bt.replay import ghost_tree, timeline, tree_at_text
from tests.replay.conftest import record_small

LIMIT_B = 200 * 1024 * 1024
FUZZ = settings(
    max_examples=150,
    deadline=2000,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**20), max_value=10**20)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(["0", "0.0", "0.1", "RUNNING", "SUCCESS", "tick", "header", "end"]),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


@pytest.fixture(scope="module")
def real_lines(tmp_path_factory: pytest.TempPathFactory) -> list[bytes]:
    path = record_small(tmp_path_factory.mktemp("fuzz"))
    return path.read_bytes().splitlines(keepends=True)


@pytest.fixture(scope="module", autouse=True)
def memory_bound() -> Iterator[None]:
    tracemalloc.start()
    yield
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < LIMIT_B, f"the reader peaked at {peak / 2**20:.0f} MB"


def read_or_refuse(path: Path, data: bytes) -> None:
    path.write_bytes(data)
    try:
        recording = read_recording(path)
    except RecordingError:
        return
    timeline(recording)
    for tick in {0, recording.last_tick}:
        tree_at_text(recording, tick)
        ghost = ghost_tree(recording, tick)
        ghost.text()
        ghost.dot().to_string()


@FUZZ
@given(data=st.binary(max_size=2000))
def test_random_bytes(tmp_path: Path, data: bytes) -> None:
    read_or_refuse(tmp_path / "random.jsonl", data)


@FUZZ
@given(data=st.binary(max_size=2000))
def test_random_bytes_after_the_mcap_magic(tmp_path: Path, data: bytes) -> None:
    read_or_refuse(tmp_path / "random.mcap", b"\x89MCAP0\r\n" + data)


@FUZZ
@given(records=st.lists(json_values, max_size=6))
def test_random_json_lines(tmp_path: Path, records: list[Any]) -> None:
    text = "".join(json.dumps(r) + "\n" for r in records)
    read_or_refuse(tmp_path / "lines.jsonl", text.encode())


@st.composite
def mutations(draw: st.DrawFn, lines: list[bytes]) -> bytes:
    out = list(lines)
    for _ in range(draw(st.integers(1, 3))):
        index = draw(st.integers(0, len(out) - 1)) if out else 0
        action = draw(st.sampled_from(["field", "cut", "drop", "dup", "swap", "bytes"]))
        if not out:
            break
        if action == "field":
            try:
                record = json.loads(out[index])
            except ValueError:
                continue
            if isinstance(record, dict) and record:
                key = draw(st.sampled_from(sorted(record)))
                record[key] = draw(json_values)
                out[index] = (json.dumps(record) + "\n").encode()
        elif action == "cut":
            out[index] = out[index][: draw(st.integers(0, len(out[index])))]
        elif action == "drop":
            del out[index]
        elif action == "dup":
            out.insert(index, out[index])
        elif action == "swap":
            other = draw(st.integers(0, len(out) - 1))
            out[index], out[other] = out[other], out[index]
        else:
            at = draw(st.integers(0, len(out[index])))
            out[index] = out[index][:at] + draw(st.binary(max_size=4)) + out[index][at:]
    return b"".join(out)


@FUZZ
@given(data=st.data())
def test_mutated_recordings(tmp_path: Path, real_lines: list[bytes], data: st.DataObject) -> None:
    read_or_refuse(tmp_path / "mutated.jsonl", data.draw(mutations(real_lines)))


@FUZZ
@given(data=st.data())
def test_mutated_node_fields(tmp_path: Path, real_lines: list[bytes], data: st.DataObject) -> None:
    header = json.loads(real_lines[0])
    node = data.draw(st.sampled_from(header["nodes"]))
    key = data.draw(st.sampled_from(["id", "name", "kind", "parent", "settings", "line", "x"]))
    node[key] = data.draw(json_values)
    lines = [(json.dumps(header) + "\n").encode(), *real_lines[1:]]
    read_or_refuse(tmp_path / "nodes.jsonl", b"".join(lines))


def test_a_header_whose_parents_do_not_give_its_ids_keeps_every_listed_node(
    tmp_path: Path, real_lines: list[bytes]
) -> None:
    # Found by test_mutated_node_fields: the wait (0.1) made a child of the set leaf (0.0).
    # Parents come before children, so the header passes its check, but the tree built from
    # it numbers the wait 0.0.0: the ghost tree keyed by the built ids lost node 0.1.
    header = json.loads(real_lines[0])
    assert [node["id"] for node in header["nodes"]] == ["0", "0.0", "0.1"]
    header["nodes"][2]["parent"] = "0.0"
    path = tmp_path / "reparented.jsonl"
    path.write_bytes(b"".join([(json.dumps(header) + "\n").encode(), *real_lines[1:]]))
    recording = read_recording(path)
    ghost = ghost_tree(recording, recording.last_tick)
    assert sorted(ghost.behaviours) == ["0", "0.0", "0.1"]
    statuses = recording.statuses_at(recording.last_tick)
    assert ghost.behaviours["0.1"].status.name == statuses.get("0.1", "INVALID")
    assert "Sequence" in ghost.text()  # drawn; a leaf's child is not (a leaf has none)
