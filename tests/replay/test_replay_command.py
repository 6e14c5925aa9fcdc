"""`bookbot replay`: output names stay in the working directory; bad ticks are errors."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.cli.conftest import bookbot_command


def replay(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*bookbot_command(), "replay", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
        check=False,
    )


def with_tree_name(record: Path, name: str) -> Path:
    lines = record.read_text().splitlines()
    header = json.loads(lines[0])
    header["tree"] = name
    record.write_text("\n".join([json.dumps(header), *lines[1:]]) + "\n")
    return record


@pytest.mark.parametrize("name", ["../../x/ESCAPED", "/tmp/abs/ESCAPED", "..", "a/b\\c"])
def test_default_output_names_stay_here(small_recording: Path, tmp_path: Path, name: str) -> None:
    work = tmp_path / "work" / "deep"
    work.mkdir(parents=True)
    record = with_tree_name(small_recording, name)
    result = replay(work, str(record), "--at", "1", "--format", "dot")
    assert result.returncode == 0 and "digraph" in result.stdout  # dot goes to stdout
    fmt = "svg" if shutil.which("dot") else "png"
    result = replay(work, str(record), "--at", "1", "--format", fmt)
    assert "Traceback" not in result.stderr
    written = sorted(
        p for p in tmp_path.rglob("*") if p.is_file() and p.suffix in (".svg", ".png", ".dot")
    )
    assert written and all(p.parent == work for p in written), written
    assert not Path("/tmp/abs").exists()


def test_at_out_of_range_is_an_error(small_recording: Path, tmp_path: Path) -> None:
    for tick in ("4", "-1"):
        result = replay(tmp_path, str(small_recording), "--at", tick)
        assert result.returncode == 2
        assert f"--at {tick}: the recording has ticks 0 to 3" in result.stderr


def test_an_image_format_needs_a_tick(small_recording: Path, tmp_path: Path) -> None:
    for fmt in ("svg", "png", "dot"):
        result = replay(tmp_path, str(small_recording), "--format", fmt)
        assert result.returncode == 2
        assert f"--format {fmt} draws one tick: give --at TICK" in result.stderr
        assert result.stdout == ""


def test_a_cut_recording_replays_with_a_warning(small_recording: Path, tmp_path: Path) -> None:
    data = small_recording.read_bytes()
    small_recording.write_bytes(data[: len(data) - 30])
    result = replay(tmp_path, str(small_recording))
    assert result.returncode == 0, result.stderr
    assert "warning" in result.stderr and "the last line is cut short" in result.stderr
    assert "the run did not finish" in result.stdout


def test_help_describes_the_command(tmp_path: Path) -> None:
    result = replay(tmp_path, "--help")
    assert result.returncode == 0 and "JSON lines or MCAP" in result.stdout
