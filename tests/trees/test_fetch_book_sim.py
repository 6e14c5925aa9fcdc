"""The trees end to end on the simulation, judged by the simulated world's ground truth.

Few and bounded: each run takes a couple of seconds of wall time.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from bookbot_bt.bench.judge import Verdict, judge
from bookbot_bt.bench.suite import load_suite
from bookbot_bt.bench.targets import CatalogueEntry, choose_target
from bookbot_bt.bench.timing import pick_time
from bookbot_bt.drivers.sim.geometry import extent_at
from bookbot_bt.runner import RunOptions, RunResult, run_tree

pytestmark = pytest.mark.slow


def _fetch_at_truth(seed: int, **params: Any) -> tuple[RunResult, Verdict, dict[str, Any]]:
    """fetch_book on the easy world, told the target's true position (a test of the tree;
    the benchmark tells it only the catalogue's)."""
    entry: CatalogueEntry = choose_target(load_suite("easy"), seed)
    found: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Any) -> None:
        found["verdict"] = judge(drivers.world, entry)
        found["time"] = pick_time(drivers.world, entry, load_suite("easy").time)
        found["grasps"] = sum(1 for _, kind, _ in drivers.world.timeline if kind == "grasp")

    y_m = entry.true_position_m
    values = {"shelf": entry.shelf, "board": entry.board, "position_m": y_m}
    values["by"] = "position"
    result = run_tree(
        "fetch_book",
        {**values, **params},
        RunOptions(seed=seed, display="quiet", on_finish=on_finish),
    )
    return result, found["verdict"], found


def test_fetch_book_takes_the_chosen_book_and_verifies_it() -> None:
    # seed 6: on seeds 1 to 5 a finger lands on a neighbour's top, which the robot used to
    # push 60 mm back into the shelf and now feels in the loads and retries (swing_down's
    # touch_load), so those take two grasps
    result, verdict, found = _fetch_at_truth(6)
    assert result.exit_code == 0 and verdict.success
    assert found["grasps"] == 1
    assert verdict.on_floor == 0
    assert found["time"].clock_s is not None and found["time"].clock_s < 30.0


def test_the_default_run_ends_with_a_result_line() -> None:
    world: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Any) -> None:
        world["truth"] = drivers.world.truth()

    result = run_tree("fetch_book", {}, RunOptions(display="quiet", on_finish=on_finish))
    assert result.exit_code == 0
    summary = result.summary()
    assert "book 2 of B1/1" in summary and "after 1 attempt" in summary
    held = world["truth"].in_gripper
    assert len(held) == 1
    target = result.blackboard["/target/book"]
    assert abs(held[0].thickness_m - target.thickness_m) < 0.003


def test_scan_shelf_merges_three_views_into_the_books_where_they_are() -> None:
    truth: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Any) -> None:
        truth["books"] = drivers.world.board_books("B1", 1)

    result = run_tree(
        "scan_shelf",
        {"shelf": "B1", "board": 1},
        RunOptions(seed=3, display="quiet", on_finish=on_finish),
    )
    assert result.exit_code == 0
    assert len(result.blackboard["/shelf/views"]) == 3
    found = [b for b in result.blackboard["/shelf/books"] if not b.partial]
    assert len(found) >= 8
    assert any(b.seen >= 2 for b in found)  # books seen twice are listed once
    spans = []
    for book in truth["books"]:
        low, high = extent_at(book.section(), np.array([0.11]))
        spans.append((float(high[0]), float(low[0])))
    for book in found:
        left, right = min(spans, key=lambda s: abs(s[0] - book.y_left_m))
        assert abs(left - book.y_left_m) < 0.003
        assert abs(right - book.y_right_m) < 0.003


def test_the_baseline_runs_one_attempt() -> None:
    result, verdict, found = _fetch_at_truth(6, attempts=1)  # seed 6: see above
    assert result.exit_code == 0
    assert found["grasps"] == 1
    assert verdict.target_held and not verdict.others_held


def test_fetch_and_return_puts_the_book_back_where_it_stood() -> None:
    world: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Any) -> None:
        world["truth"] = drivers.world.truth()

    result = run_tree("fetch_and_return", {}, RunOptions(display="quiet", on_finish=on_finish))
    assert result.exit_code == 0
    truth = world["truth"]
    assert truth.in_gripper == () and truth.on_floor == ()
    assert result.blackboard["/target/book"] is None
    # Every book of the board stands in its own place again: within 2 cm of where it was
    # generated (the returned one goes back into its gap, a little deeper or shallower),
    # except those that fell when their prop was taken out and the books they fell onto:
    # the gap they leant into is put right by the returned book pressing them back.
    fell = {word for event in truth.events if "lost its prop" in event for word in event.split()}
    board = truth.shelf_books("B1", 1)
    settled = [book for book in board if book.id not in fell]
    assert board and max(book.displacement_m for book in settled) < 0.02
    assert max(book.displacement_m for book in board) < 0.08
