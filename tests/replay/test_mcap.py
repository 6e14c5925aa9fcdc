"""MCAP recordings: the same records as JSON lines, plus driver readings and images."""

from __future__ import annotations

import io
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader

from bookbot_bt.drivers.interfaces import Frame
from bookbot_bt.recording import RecordingError, read_recording
from bookbot_bt.recording.taps import TappedCamera
from bookbot_bt.replay import ghost_tree, timeline
from bookbot_bt.runner import RunOptions, run_tree
from tests.replay.conftest import TREE


def run_small(directory: Path, name: str) -> Path:
    tree = directory / "small.yaml"
    tree.write_text(TREE)
    record = directory / name
    options = RunOptions(display="quiet", stream=io.StringIO(), record=record, rate_hz=10)
    run_tree(str(tree), options=options)
    return record


def messages(path: Path) -> list[tuple[Any, Any, Any]]:
    with path.open("rb") as file:
        return list(make_reader(file).iter_messages())


def test_both_formats_replay_alike(tmp_path: Path) -> None:
    jsonl = read_recording(run_small(tmp_path, "run.jsonl"))
    mcap = read_recording(run_small(tmp_path, "run.mcap"))
    without_wall = [line for line in timeline(jsonl).splitlines() if "wall" not in line]
    assert [line for line in timeline(mcap).splitlines() if "wall" not in line] == without_wall
    for tick in range(jsonl.last_tick + 1):
        assert ghost_tree(mcap, tick).text() == ghost_tree(jsonl, tick).text()
    topics = Counter(channel.topic for _, channel, _ in messages(tmp_path / "run.mcap"))
    assert topics["/bookbot/header"] == 1 and topics["/tree/state"] == 3
    assert topics["/tree/end"] == 1 and topics["/blackboard"] == 1


def test_a_cut_mcap_keeps_its_complete_part(tmp_path: Path) -> None:
    path = run_small(tmp_path, "run.mcap")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    try:
        recording = read_recording(path)
    except RecordingError as error:  # cut inside the one chunk: nothing complete to keep
        assert "not a readable MCAP file" in str(error) or "no header" in str(error)
    else:
        assert recording.warnings and "cut short" in recording.warnings[0]


@pytest.mark.slow
def test_a_scan_records_readings_frames_and_overlays(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    record = tmp_path / "scan.mcap"
    frames: list[Frame] = []
    tap = TappedCamera.tap

    def keep(self: TappedCamera, frame: Frame) -> None:
        frames.append(frame)
        tap(self, frame)

    monkeypatch.setattr(TappedCamera, "tap", keep)
    # the first frames come at about 13.9 s of the clock (the base's turns are
    # acceleration-limited): stop soon after them
    options = RunOptions(display="quiet", stream=io.StringIO(), record=record, timeout_s=15.0)
    run_tree("scan_shelf", options=options)
    found = messages(record)
    schemas = {channel.topic: schema.name for schema, channel, _ in found}
    assert schemas["/robot/joints"] == "foxglove.JointStates"
    assert schemas["/robot/base_pose"] == "foxglove.PoseInFrame"
    assert schemas["/camera/image"] == "foxglove.RawImage"
    assert schemas["/perception/overlay"] == "foxglove.CompressedImage"
    images = [m.data for _, channel, m in found if channel.topic == "/camera/image"]
    assert frames and len(images) == len(frames)
    assert all(f.image.tobytes() in data for f, data in zip(frames, images, strict=True))
    overlays = [m.data for _, channel, m in found if channel.topic == "/perception/overlay"]
    assert overlays and all(b"\x89PNG" in data for data in overlays)
    joints = [m for _, channel, m in found if channel.topic == "/robot/joints"]
    assert len(joints) >= 100  # every 0.1 s of clock over 13 s
    assert read_recording(record).header["tree"] == "scan_shelf"
