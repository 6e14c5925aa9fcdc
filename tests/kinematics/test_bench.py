"""`bookbot bench kinematics` runs and reports its figures (small counts; no timing asserts)."""

from __future__ import annotations

import json

import pytest

from bookbot_bt.cli import main


def test_bench_reports_json(capsys: pytest.CaptureFixture[str]) -> None:
    main(["bench", "kinematics", "--json", "--poses", "30", "--plans", "2"])
    report = json.loads(capsys.readouterr().out)
    assert [s["frame"] for s in report["ik"]] == ["hand", "gripper"]
    for study in report["ik"]:
        assert study["poses"] == 30
        assert study["success_rate"] == 1.0
        assert study["worst_position_mm"] < 0.1
        assert study["median_ms"] > 0
    assert report["plans"]["planned"] == 2
    assert set(report["targets_met"]) == {"ik_median", "ik_success", "plan_time"}
