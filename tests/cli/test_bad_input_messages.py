"""Bad input that used to end in a traceback now exits 2 with a message naming it; outputs
are checked before the work that would fill them."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
import yaml

from bookbot_bt.cli import main
from bookbot_bt.config import DATA_DIR
from bookbot_bt.drivers.factory import build_drivers

SENSOR = yaml.safe_load((DATA_DIR / "sensor.yaml").read_text())


def sensor_file(tmp_path: Path, **camera: Any) -> Path:
    data = {**SENSOR, "camera": {**SENSOR["camera"], **camera}}
    path = tmp_path / "sensor.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    status = main(argv)
    err = capsys.readouterr().err
    assert status == 2, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"camera_matrix": [[500, 0, 256], [0, 500, 220], [0, 0, 0]]}, "singular"),
        ({"camera_matrix": [[500, 0, 256], [1000, 0, 440], [0, 0, 1]]}, "pinhole"),
        ({"camera_matrix": [[0, 0, 256], [0, 500, 220], [0, 0, 1]]}, "fx, fy > 0"),
        ({"image_size": [100000, 100000]}, "8..16384"),
    ],
)
def test_a_sensor_file_that_cannot_be_a_camera_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: dict[str, Any], words: str
) -> None:
    frame = tmp_path / "frame.png"
    frame.write_bytes(b"")
    path = sensor_file(tmp_path, **change)
    err = exit_2(["perceive", "--laser", str(frame), "--sensor", str(path)], capsys)
    assert str(path) in err and "camera." in err and words in err


def test_non_utf8_config_and_sensor_files_name_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "latin.yaml"
    bad.write_bytes("devices: {base: caf\u00e9}\n".encode("latin-1"))
    assert "not UTF-8 text" in exit_2(["devices", "check", "--config", str(bad)], capsys)
    frame = tmp_path / "frame.png"
    frame.write_bytes(b"")
    err = exit_2(["perceive", "--laser", str(frame), "--sensor", str(bad)], capsys)
    assert str(bad) in err and "not UTF-8 text" in err


def test_outputs_are_checked_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import bookbot_bt.perception.calibration as calibration

    def never(*_args: Any, **_kwargs: Any) -> Any:
        raise AssertionError("calibrated before checking the output")

    monkeypatch.setattr(calibration, "calibrate_camera", never)
    image = tmp_path / "board.png"
    image.write_bytes(b"")
    missing = tmp_path / "missing-dir" / "x.yaml"
    err = exit_2(["calibrate", "camera", str(image), "-o", str(missing)], capsys)
    assert "no such directory" in err and str(missing) in err
    err = exit_2(["perceive", "--laser", str(image), "--overlay", str(tmp_path / "out")], capsys)
    assert "--overlay" in err and ".png" in err
    err = exit_2(
        ["show", "demo", "--format", "png", "-o", str(tmp_path / "nope" / "x.png")], capsys
    )
    assert "no such directory" in err


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_sim_render_into_a_read_only_directory_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert "cannot" in exit_2(["sim", "render", "-o", str(locked / "out")], capsys)
    finally:
        locked.chmod(0o700)


def test_sim_render_onto_a_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    taken = tmp_path / "taken"
    taken.write_text("")
    assert "not a directory" in exit_2(["sim", "render", "-o", str(taken)], capsys)


def test_calibrate_refuses_a_board_too_big_to_search(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    image = tmp_path / "board.png"
    image.write_bytes(b"")
    argv = ["calibrate", "camera", str(image), "-o", str(tmp_path / "s.yaml")]
    assert "--board" in exit_2([*argv, "--board", "99999x99999"], capsys)


def test_build_drivers_is_unchanged_for_the_shipped_simulation() -> None:
    from bookbot_bt.config import load_config

    assert build_drivers(load_config()).close_all() == []
