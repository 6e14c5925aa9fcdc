"""`bookbot perceive` and `bookbot calibrate` end to end on rendered frames."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from bookbot_bt.cli import main
from bookbot_bt.perception import SensorModel, dump_sensor
from bookbot_bt.perception.evaluate import bench_scene
from bookbot_bt.perception.render import ground_truth, render_flat_board, render_pair
from bookbot_bt.perception.render.boards import facing_board

from .test_calibration import chessboards


@pytest.fixture(scope="module")
def frames(sensor: SensorModel, tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("frames")
    scene, T, options, rng = bench_scene(3, 1)
    laser, plain = render_pair(scene, T, sensor, rng, options)
    cv2.imwrite(str(folder / "laser.png"), laser)
    cv2.imwrite(str(folder / "scene.png"), plain)
    cv2.imwrite(str(folder / "small.png"), laser[:200, :300])
    (folder / "truths.json").write_text(
        json.dumps([t.thickness for t in ground_truth(scene, T, sensor) if not t.partial])
    )
    (folder / "notes.png").write_text("not an image")
    return folder


def test_perceive_prints_json_and_draws_an_overlay(
    frames: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    overlay = frames / "overlay.png"
    status = main(
        [
            "perceive",
            "--laser", str(frames / "laser.png"),
            "--scene", str(frames / "scene.png"),
            "--json",
            "--overlay", str(overlay),
        ]
    )  # fmt: skip
    assert status == 0
    books = json.loads(capsys.readouterr().out)["books"]
    whole = [b["thickness_m"] for b in books if not b["partial"]]
    truths = json.loads((frames / "truths.json").read_text())
    assert len(whole) == len(truths)
    assert np.allclose(sorted(whole), sorted(truths), atol=0.002)
    assert {"y_left_m", "y_right_m", "spine_x_m", "lean_deg"} <= set(books[0])
    image = cv2.imread(str(overlay))
    assert image is not None and image.shape == (440, 512, 3)


def test_perceive_prints_a_table(frames: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["perceive", "--laser", str(frames / "laser.png"), "--method", "paper"]) == 0
    out = capsys.readouterr().out
    assert "book(s), left to right" in out and "lean" in out


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("missing.png", "no such file"),
        ("notes.png", "not an image"),
        ("small.png", "300 x 200"),
        ("scene.png", "no laser stripe"),
    ],
)
def test_perceive_bad_input_exits_2_naming_the_file(
    frames: Path, capsys: pytest.CaptureFixture[str], name: str, message: str
) -> None:
    assert main(["perceive", "--laser", str(frames / name)]) == 2
    err = capsys.readouterr().err
    assert message in err and name in err


def test_calibrate_camera_writes_the_camera_part(
    sensor: SensorModel, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    paths = []
    for name, image in chessboards(sensor, 8, seed=2):
        cv2.imwrite(str(tmp_path / name), image)
        paths.append(str(tmp_path / name))
    cv2.imwrite(str(tmp_path / "empty.png"), np.full((440, 512), 100, np.uint8))
    out = tmp_path / "sensor.yaml"
    args = ["calibrate", "camera", *paths, str(tmp_path / "empty.png"), "--board", "9x6"]
    assert main([*args, "--square-mm", "25", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "rms reprojection error" in captured.out
    assert "empty.png: board not found" in captured.err
    written = SensorModel.from_yaml(out)
    assert abs(written.fx / sensor.fx - 1) < 0.005 and abs(written.fy / sensor.fy - 1) < 0.005
    assert written.baseline_m == pytest.approx(0.1)  # the laser part is kept
    assert main(["calibrate", "camera", *paths, "--board", "nine", "-o", str(out)]) == 2


def test_calibrate_laser_writes_the_plane(
    sensor: SensorModel, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = tmp_path / "base.yaml"
    base.write_text(dump_sensor(sensor))
    rng = np.random.default_rng(8)
    items = []
    for distance in (0.21, 0.27, 0.32):
        laser, plain = render_flat_board(sensor, facing_board(distance), rng)
        cv2.imwrite(str(tmp_path / f"l{distance}.png"), laser)
        cv2.imwrite(str(tmp_path / f"p{distance}.png"), plain)
        items.append(f"{tmp_path / f'l{distance}.png'},{tmp_path / f'p{distance}.png'}")
    out = tmp_path / "out.yaml"
    args = ["calibrate", "laser", "--sensor", str(base), *items]
    assert main([*args, "--distance-mm", "210", "270", "320", "-o", str(out)]) == 0
    assert "D = " in capsys.readouterr().out
    written = SensorModel.from_yaml(out)
    assert written.tilt_rad == pytest.approx(sensor.tilt_rad, abs=0.002)
    assert main([*args, "--distance-mm", "210"]) == 2
