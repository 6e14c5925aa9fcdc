"""`bookbot bench drivers` runs end to end and reports every figure (not timed here)."""

from __future__ import annotations

import json

import pytest

from bookbot_bt.cli import main


def test_bench_reports_the_three_figures(capsys: pytest.CaptureFixture[str]) -> None:
    main(["bench", "drivers", "--json", "--samples", "5", "--seconds", "0.05", "--packets", "50"])
    figures = json.loads(capsys.readouterr().out)
    assert figures["sync_read_7"]["servos"] == 7 and figures["sync_read_7"]["samples"] == 5
    assert figures["sync_read_7"]["median_ms"] > 0
    assert (
        figures["sync_read_7"]["bytes_on_the_wire"] == 21 + 7 * 15
    )  # 14 + 7 ids; 11 + 4 bytes each
    assert figures["arm_control"]["cycles"] > 0 and figures["arm_control"]["retries"] == 0
    assert figures["codec"]["packets"] == 50
    slow, fast = figures["sync_read_7_at_1mbaud"], figures["sync_read_7"]
    assert slow["median_ms"] >= slow["wire_time_at_1mbaud_ms"]  # the wire time was spent
    assert fast["samples"] == slow["samples"]
    assert "meets_target" in figures["arm_control_at_1mbaud"]
