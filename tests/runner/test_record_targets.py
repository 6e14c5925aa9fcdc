"""`--record` never destroys what the run reads, nor a file that is not a recording."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from tests.cli.conftest import bookbot_command

TREE = "tree: mydemo\nroot: {wait: {seconds: 0.1}}\n"


def run(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*bookbot_command(), "run", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
        check=False,
    )


@pytest.fixture
def demo(tmp_path: Path) -> Path:
    tree = tmp_path / "mydemo.yaml"
    tree.write_text(TREE)
    return tree


def test_recording_onto_the_tree_is_refused(demo: Path) -> None:
    result = run(demo.parent, "mydemo.yaml", "--quiet", "--record", "mydemo.yaml")
    assert result.returncode == 2, result.stderr
    assert "--record mydemo.yaml: that is the tree file of this run" in result.stderr
    assert demo.read_text() == TREE
    assert "Traceback" not in result.stderr


def test_recording_onto_the_config_or_sensor_is_refused(demo: Path, tmp_path: Path) -> None:
    data = Path(__file__).resolve().parents[2] / "bookbot_bt" / "data"
    sensor = tmp_path / "sensor.yaml"
    sensor.write_bytes((data / "sensor.yaml").read_bytes())
    config = tmp_path / "robot.yaml"
    text = (data / "robot.yaml").read_text() + "sensor: sensor.yaml\n"
    config.write_text(text)
    before = sensor.read_bytes()
    for target, role in ((config, "the config file"), (sensor, "the sensor file")):
        result = run(
            tmp_path, str(demo), "--quiet", "--config", str(config), "--record", str(target)
        )
        assert result.returncode == 2, result.stderr
        assert f"that is {role} of this run" in result.stderr
    assert sensor.read_bytes() == before and config.read_text() == text


def test_an_existing_file_that_is_not_a_recording(demo: Path, tmp_path: Path) -> None:
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n")
    result = run(tmp_path, str(demo), "--quiet", "--record", str(notes))
    assert result.returncode == 2
    assert "exists and is not a bookbot recording; not overwriting it" in result.stderr
    assert notes.read_text() == "my notes\n"
    forced = run(tmp_path, str(demo), "--quiet", "--record", str(notes), "--force")
    assert forced.returncode == 0, forced.stderr
    assert notes.read_text().startswith('{"type":"header"')


def test_an_old_recording_is_overwritten(demo: Path, tmp_path: Path) -> None:
    record = tmp_path / "run.jsonl"
    for _ in range(2):
        result = run(tmp_path, str(demo), "--quiet", "--record", str(record))
        assert result.returncode == 0, result.stderr
    assert record.read_text().count('"type":"header"') == 1


def test_a_missing_directory_is_refused_before_the_run(demo: Path, tmp_path: Path) -> None:
    result = run(tmp_path, str(demo), "--quiet", "--record", "nowhere/run.jsonl")
    assert result.returncode == 2
    assert "directory nowhere does not exist" in result.stderr
