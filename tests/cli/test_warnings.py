"""Doubtful input is said out loud: a missing BOOKBOT_TREES directory, a tree name found
twice, a saturated or stripe-less frame, the same calibration image given again."""

from __future__ import annotations

import logging
from pathlib import Path

import cv2
import numpy as np
import pytest

from bookbot_bt.cli import main
from bookbot_bt.commands.perceive import frame_warnings
from bookbot_bt.loader import search

TREE = "tree: demo\nroot: {success: {}}\n"


@pytest.fixture(autouse=True)
def fresh_warnings(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(search, "_said", set())


def test_a_missing_trees_directory_and_a_name_found_twice_warn_naming_both_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "demo.yaml").write_text(TREE)
    missing = tmp_path / "gone"
    monkeypatch.setenv(search.TREES_ENV, f"{missing}:{mine}")
    with caplog.at_level(logging.WARNING, logger="bookbot.loader"):
        found = search.find_tree("demo")
        search.find_tree("demo")  # said once, not at every lookup
    assert found == (mine / "demo.yaml").resolve()
    messages = [record.getMessage() for record in caplog.records]
    assert messages.count(f"{search.TREES_ENV}: no such directory {missing}") == 1
    twice = [m for m in messages if "found twice" in m]
    assert len(twice) == 1
    assert str(mine / "demo.yaml") in twice[0] and str(search.project_trees_dir()) in twice[0]


def test_a_single_tree_does_not_warn(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="bookbot.loader"):
        assert search.find_tree("fetch_book") is not None
    assert not caplog.records


def test_saturated_and_stripe_less_frames_are_warned_about() -> None:
    saturated = np.full((440, 512), 255, dtype=np.uint8)
    assert any("saturated" in w for w in frame_warnings(saturated, 512, 3, "f.png"))
    dark = np.zeros((440, 512), dtype=np.uint8)
    warnings = frame_warnings(dark, 12, 0, "f.png")
    assert any("only 12 of 512 columns" in w for w in warnings)
    assert any("no books" in w for w in warnings)
    assert frame_warnings(dark, 400, 5, "f.png") == []


def test_calibrate_refuses_the_same_image_given_again(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    board = tmp_path / "board.png"
    cv2.imwrite(str(board), np.indices((440, 512)).sum(axis=0).astype(np.uint8))
    copy = tmp_path / "copy.png"
    copy.write_bytes(board.read_bytes())
    argv = [
        "calibrate",
        "camera",
        str(board),
        str(copy),
        str(board),
        "-o",
        str(tmp_path / "s.yaml"),
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"{copy} is the same image as {board}" in err


@pytest.mark.parametrize(("scale", "status"), [(1.0, 0), (20.0, 2)])
def test_calibrate_refuses_a_laser_fit_with_a_non_physical_baseline(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], scale: float, status: int
) -> None:
    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import SensorModel
    from bookbot_bt.perception.render import render_flat_board
    from bookbot_bt.perception.render.boards import facing_board

    sensor_path = DATA_DIR / "sensor.yaml"
    sensor = SensorModel.from_yaml(sensor_path)
    rng = np.random.default_rng(4)
    frames, distances = [], []
    for distance in (0.2, 0.26, 0.33):
        laser, plain = render_flat_board(sensor, facing_board(distance), rng)
        laser_png, plain_png = tmp_path / f"l{distance}.png", tmp_path / f"p{distance}.png"
        cv2.imwrite(str(laser_png), laser)
        cv2.imwrite(str(plain_png), plain)
        frames.append(f"{laser_png},{plain_png}")
        distances.append(f"{distance * 1000 * scale:g}")  # scale 20: the boards' mm misread
    argv = ["calibrate", "laser", *frames, "--sensor", str(sensor_path), "--distance-mm"]
    assert main([*argv, *distances]) == status
    err = capsys.readouterr().err
    assert ("not a physical projector" in err) == (status == 2), err
