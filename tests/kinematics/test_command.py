"""`bookbot robot show`: the tree as text, the picture as PNG, bad input refused."""

from __future__ import annotations

from pathlib import Path

import cv2
import pytest

from bookbot_bt.cli import main


def test_show_txt_lists_joints_limits_and_frames(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "show"]) == 0
    out = capsys.readouterr().out
    for joint in ("base_x", "base_yaw", "j1", "j6", "finger_left"):
        assert joint in out
    for frame in ("camera", "laser", "hand", "finger_left_tip", "finger_right_tip"):
        assert frame in out
    assert "[ -170.0,  +170.0] deg" in out  # j1's limits
    assert "100 mm below the camera, tilted 20.0 deg up" in out


def test_show_png_draws_the_pose(tmp_path: Path) -> None:
    home, scan = tmp_path / "home.png", tmp_path / "scan.png"
    assert main(["robot", "show", "--format", "png", "-o", str(home)]) == 0
    assert main(["robot", "show", "--format", "png", "--pose", "scan", "-o", str(scan)]) == 0
    a, b = cv2.imread(str(home)), cv2.imread(str(scan))
    assert a is not None and b is not None and a.shape == (640, 640, 3)
    assert (a != b).any()  # a different pose is a different picture
    assert (a < 128).any()  # something is drawn


def test_show_png_refuses_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = str(tmp_path / "x.png")
    args = ["robot", "show", "--format", "png", "-o", out]
    assert main([*args, "--arm-deg", "0", "0", "0", "0", "0", "300"]) == 2
    assert "j6 (300 deg)" in capsys.readouterr().err
    assert main([*args, "--gripper-mm", "90"]) == 2
    assert "--gripper-mm" in capsys.readouterr().err
    assert main(["robot", "show", "--urdf", str(tmp_path / "none.urdf")]) == 2
    assert "no such robot description" in capsys.readouterr().err
