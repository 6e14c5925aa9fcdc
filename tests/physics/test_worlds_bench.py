"""The two-world benchmark's table: trials paired by seed, disagreements with both causes."""

from __future__ import annotations

from dataclasses import replace

from bookbot_bt.bench.suite import load_suite
from bookbot_bt.bench.trial import TrialRecord
from bookbot_bt.bench.worlds import Timed, compare, disagreements, render_comparison, work_both

BASE = TrialRecord(
    suite="paper",
    world="geometric",
    verify=True,
    seed=0,
    target="B1-1-03",
    fault="",
    fault_fired=False,
    success=True,
    tree_success=True,
    unnoticed=False,
    attempts=1,
    pick_time_s=20.0,
    clock_pick_s=18.0,
    frames=4,
    plans=3,
    on_floor=0,
    disturbed=0,
    wrong_books=0,
    place="gripper",
    cause="",
    reason="",
    position_error_m=0.01,
    clock_s=36.0,
    wall_s=3.0,
)


def _pair(seed: int, geometric: str, physics: str) -> list[TrialRecord]:
    out = []
    for world, cause in (("geometric", geometric), ("physics", physics)):
        out.append(replace(BASE, world=world, seed=seed, success=cause == "", cause=cause))
    return out


def test_only_trials_whose_outcomes_differ_are_listed_with_each_worlds_cause() -> None:
    records = (
        _pair(0, "", "")
        + _pair(1, "", "Extract: the book slipped out of the gripper [book on the floor]")
        + _pair(2, "Grasp: nothing held [target pushed]", "")
        + _pair(3, "Grasp: nothing held [target pushed]", "Grasp: nothing held [target pushed]")
        + _pair(4, "Grasp: nothing held [target pushed]", "unnoticed: book on the floor")
    )
    found = disagreements(records)
    assert [d.seed for d in found] == [1, 2, 4]
    assert [d.kind for d in found] == ["geometric only", "physics only", "both failed"]
    assert found[0].physics.startswith("Extract: the book slipped")
    assert found[2].geometric.startswith("Grasp") and found[2].physics.startswith("unnoticed")


def test_the_comparison_reports_agreement_speed_and_the_table() -> None:
    records = _pair(0, "", "") + _pair(1, "", "Extract: slipped [book on the floor]")
    timed = [
        Timed(r, 4.0 if r.world == "geometric" else 9.0)
        for r in (replace(r, wall_s=2.0 if r.world == "geometric" else 6.0) for r in records)
    ]
    figures = compare(timed, [load_suite("paper")], [True])
    assert figures["pairs"] == 2 and figures["agreement_rate"] == 0.5
    assert figures["speed"]["physics"]["median_sim_s_per_wall_s"] == 6.0
    assert figures["speed"]["physics_over_geometric_wall"] == 2.25
    text = render_comparison(figures)
    assert "trials where the outcomes differ" in text and "Extract: slipped" in text


def test_every_trial_runs_on_both_worlds_with_the_same_seed() -> None:
    suite = load_suite("easy")
    work = work_both([suite], 4, 10, [True, False])
    # 4 clean trials and one fault trial (a quarter of 4) per mode, on each world
    assert len(work) == (4 + 1) * 2 * 2
    for world in ("geometric", "physics"):
        mine = [w for w in work if w[4] == world]
        assert sorted(w[1] for w in mine if not w[3]) == [10, 10, 11, 11, 12, 12, 13, 13]
        assert [(w[1], w[3]) for w in mine if w[3]] == [(14, "stack"), (14, "stack")]
