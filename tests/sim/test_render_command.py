"""`bookbot sim render`: frames, a top-down picture and the board's truth, or exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from bookbot_bt.cli import main


def test_render_writes_frames_top_view_and_truth(tmp_path: Path) -> None:
    status = main(["sim", "render", "--seed", "2", "--shelf", "A2", "-o", str(tmp_path)])
    assert status == 0
    on = cv2.imread(str(tmp_path / "laser_on.png"), cv2.IMREAD_GRAYSCALE)
    off = cv2.imread(str(tmp_path / "laser_off.png"), cv2.IMREAD_GRAYSCALE)
    top = cv2.imread(str(tmp_path / "library.png"))
    assert on is not None and off is not None and top is not None
    assert on.shape == off.shape == (440, 512)
    assert np.count_nonzero(on > 200) > np.count_nonzero(off > 200)
    assert top.ndim == 3 and top.shape[0] > 300
    truth = json.loads((tmp_path / "books.json").read_text())
    assert truth["shelf"] == "A2" and truth["seed"] == 2
    assert truth["books"] and all(b["id"].startswith("A2-0-") for b in truth["books"])


@pytest.mark.parametrize(
    "argv", [["--shelf", "Z9"], ["--shelf", "A1", "--board", "7"], ["--seed", "-3"]]
)
def test_bad_input_exits_2(
    tmp_path: Path, argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sim", "render", "-o", str(tmp_path), *argv]) == 2
    assert capsys.readouterr().err.strip()


def test_a_recorded_run_is_rendered_at_chosen_ticks(tmp_path: Path) -> None:
    record = tmp_path / "run.jsonl"
    main(["run", "fetch_book", "--seed", "1", "--quiet", "--timeout", "3", "--record", str(record)])
    first, second = tmp_path / "a", tmp_path / "b"
    argv = ["sim", "render", "--record", str(record), "--at", "20", "--at", "50"]
    assert main([*argv, "-o", str(first)]) == 0
    assert main([*argv, "-o", str(second)]) == 0
    for name in ("tick_0020_laser_on.png", "tick_0050_library.png", "tick_0050_truth.json"):
        assert (first / name).read_bytes() == (second / name).read_bytes()
    early = json.loads((first / "tick_0020_truth.json").read_text())
    later = json.loads((first / "tick_0050_truth.json").read_text())
    assert early["clock_s"] < later["clock_s"]
    assert early["base"] != later["base"]  # the base is driving to the shelf
    assert main([*argv[:4], "--at", "100000", "-o", str(first)]) == 2
