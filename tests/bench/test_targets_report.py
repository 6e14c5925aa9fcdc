"""Targets come as a catalogue gives them; the figures are honest statistics."""

from __future__ import annotations

import math

import pytest

from bookbot_bt.bench.report import percentile, summarise, wilson
from bookbot_bt.bench.suite import load_suite
from bookbot_bt.bench.targets import THIN_M, choose_target
from bookbot_bt.bench.trial import TrialRecord, parameters


def test_the_catalogue_position_is_wrong_by_up_to_the_suites_error() -> None:
    suite = load_suite("paper")
    errors = []
    for seed in range(40):
        entry = choose_target(suite, seed)
        error = entry.position_m - entry.true_position_m
        assert abs(error) <= suite.targets.position_error_m + 0.001
        assert abs(entry.thickness_m) > 0
        errors.append(abs(error))
    # spread over the whole range, not the truth with a little noise
    assert max(errors) > 0.1 and sum(e < 0.01 for e in errors) < 10


def test_hard_targets_come_from_every_shelf_and_board() -> None:
    suite = load_suite("hard")
    places = {(e.shelf, e.board) for e in (choose_target(suite, s) for s in range(60))}
    assert len({shelf for shelf, _ in places}) >= 5
    assert len({board for _, board in places}) >= 2


def test_stack_faults_are_drawn_on_thin_books() -> None:
    entry = choose_target(load_suite("paper"), 3, "stack")
    assert entry.thickness_m <= THIN_M + 0.003


def test_the_robot_is_told_the_catalogue_only() -> None:
    entry = choose_target(load_suite("paper"), 5)
    declared = {"shelf", "board", "position_m", "by", "attempts", "y_m", "verify"}
    told = parameters(entry, declared, verify=False)
    assert told == {
        "shelf": entry.shelf,
        "board": entry.board,
        "position_m": entry.position_m,
        "by": "position",
        "attempts": 1,
        "verify": False,
    }
    assert parameters(entry, declared, verify=True)["position_m"] != entry.true_position_m


def test_wilson_interval_matches_the_formula() -> None:
    low, high = wilson(194, 200)
    assert low == pytest.approx(0.9360, abs=5e-4) and high == pytest.approx(0.9862, abs=5e-4)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == pytest.approx(1.0)
    assert wilson(0, 0) == (0.0, 1.0)
    assert percentile([1.0, 2.0, 3.0, 4.0], 0.5) == 2.5


def _record(seed: int, **changes: object) -> TrialRecord:
    base: dict[str, object] = dict(
        suite="paper", world="geometric", verify=True, seed=seed, target="B1-1-03", fault="",
        fault_fired=False, success=True, tree_success=True, unnoticed=False, attempts=1,
        pick_time_s=20.0 + seed, clock_pick_s=10.0, frames=6, plans=3, on_floor=0,
        disturbed=0, wrong_books=0, place="target in the gripper", cause="", reason="",
        position_error_m=0.1, clock_s=40.0, wall_s=2.0,
    )  # fmt: skip
    base.update(changes)
    return TrialRecord(**base)  # type: ignore[arg-type]


def test_the_summary_has_the_issues_keys_and_counts_faults_apart() -> None:
    records = [_record(s) for s in range(8)]
    records.append(_record(8, success=False, attempts=3, cause="grasp failed [x]"))
    records.append(_record(9, attempts=2))
    records.append(_record(10, fault="stack", fault_fired=True, success=False))
    records.append(
        _record(11, fault="drop", fault_fired=True, success=False, unnoticed=True, on_floor=1)
    )
    records.append(_record(12, fault="neighbour", fault_fired=False, success=False))
    figures = summarise(records)
    for key in (
        "suite", "trials", "success_rate", "success_ci95", "first_attempt_success_rate",
        "unnoticed_failures", "verify_catch_rate", "books_on_floor", "books_disturbed",
        "median_pick_time_s", "p95_pick_time_s", "failure_causes",
    ):  # fmt: skip
        assert key in figures
    assert figures["trials"] == 10
    assert figures["success_rate"] == 0.9 and figures["first_attempt_success_rate"] == 0.8
    assert figures["verify_catch_rate"] == 0.5  # one of the two faults that fired
    assert figures["books_on_floor"] == 0  # the fault trials are counted apart
    assert figures["failure_causes"] == {"grasp failed [x]": 1}
    low, high = figures["success_ci95"]
    assert low < 0.9 < high and not math.isnan(low)
