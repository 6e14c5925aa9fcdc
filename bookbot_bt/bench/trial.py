"""One benchmark trial: a fresh world, a catalogue target, the tree, the world's verdict.

`run_trial` returns a `TrialRecord`, a plain frozen record (no world, no tree) that can be
pickled across processes and compared between worlds (`bookbot_bt.bench.worlds`).
"""

from __future__ import annotations

import logging
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from bookbot_bt.bench.causes import cause_of, skill_failures
from bookbot_bt.bench.judge import Verdict, judge
from bookbot_bt.bench.suite import Suite
from bookbot_bt.bench.targets import CatalogueEntry, choose_target, world_config
from bookbot_bt.bench.timing import PickTime, pick_time

#: The tree the bench runs.
TREE = "fetch_book"


@dataclass(frozen=True)
class TrialRecord:
    """One trial's outcome, judged by the world."""

    suite: str
    world: str
    verify: bool  # verify+retry on (the tree as shipped) or off (one attempt, no check)
    seed: int
    target: str
    fault: str  # injected fault kind ("" for a clean trial)
    fault_fired: bool
    success: bool
    tree_success: bool
    unnoticed: bool  # the tree reported success, the world says otherwise
    attempts: int  # grasps the robot closed
    pick_time_s: float | None  # charged: clock + frames and plans at their stated cost
    clock_pick_s: float | None  # the simulated clock alone
    frames: int
    plans: int
    on_floor: int
    disturbed: int
    wrong_books: int
    place: str
    cause: str
    reason: str
    position_error_m: float  # how wrong the catalogue's position was
    clock_s: float
    wall_s: float

    @property
    def caught(self) -> bool:
        """An injected fault that fired and did not end in an unnoticed failure."""
        return self.fault_fired and not self.unnoticed


def tree_parameters(tree: str = TREE) -> set[str]:
    """The parameter names a tree declares."""
    from bookbot_bt.loader import resolve_tree

    data = yaml.safe_load(resolve_tree(tree).read_text()) or {}
    return set((data.get("parameters") or {}).keys())


def parameters(entry: CatalogueEntry, declared: set[str], *, verify: bool) -> dict[str, Any]:
    """What the tree is told: the catalogue entry, and whether to check and retry."""
    params: dict[str, Any] = {"shelf": entry.shelf, "board": entry.board}
    params["position_m"] = entry.position_m
    if "by" in declared:
        params["by"] = "position"
    if "thickness_m" in declared:
        params["thickness_m"] = entry.thickness_m
    if "row_m" in declared and entry.row_m:
        params["row_m"] = list(entry.row_m)
        params["row_index"] = entry.row_index
    if not verify:
        if "attempts" in declared:
            params["attempts"] = 1
        if "verify" in declared:
            params["verify"] = False
    return {key: value for key, value in params.items() if key in declared}


def run_trial(
    suite: Suite, seed: int, *, verify: bool, fault: str = "", world: str | None = None
) -> TrialRecord:
    """Run one trial on a world made from ``seed`` and judge it by the world."""
    log = logging.getLogger("bookbot")
    level = log.level
    log.setLevel(logging.CRITICAL)  # a trial is quiet; the caller's level comes back after
    try:
        return _run_trial(suite, seed, verify=verify, fault=fault, world=world)
    finally:
        log.setLevel(level)


def _run_trial(
    suite: Suite, seed: int, *, verify: bool, fault: str, world: str | None
) -> TrialRecord:
    from bookbot_bt.runner import RunOptions, run_tree

    entry = choose_target(suite, seed, fault)
    config = world_config(suite, seed, world)
    if fault:
        config = config.with_sim(fault={"kind": fault, "book": entry.book_id})
    found: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Mapping[str, Any]) -> None:
        found["verdict"] = judge(drivers.world, entry)
        on_clock = blackboard.get("/work/charged_s") or 0.0
        found["timing"] = pick_time(drivers.world, entry, suite.time, float(on_clock))
        found["fired"] = bool(getattr(drivers.world, "fault_fired", ""))
        found["grasps"] = sum(1 for _, kind, _ in drivers.world.timeline if kind == "grasp")

    params = parameters(entry, tree_parameters(), verify=verify)
    with tempfile.TemporaryDirectory(prefix="bookbot-trial-") as folder:
        options = RunOptions(
            config=config,
            timeout_s=suite.timeout_s,
            display="quiet",
            on_finish=on_finish,
            record=Path(folder) / "run.jsonl",
        )
        result = run_tree(TREE, params, options)
        failures = skill_failures(Path(folder) / "run.jsonl")
    verdict: Verdict = found["verdict"]
    timing: PickTime = found["timing"]
    tree_success = result.exit_code == 0
    success = tree_success and verdict.success

    return TrialRecord(
        suite=suite.name,
        world=str(config.sim.get("world", "geometric")),
        verify=verify,
        seed=seed,
        target=entry.book_id,
        fault=fault,
        fault_fired=bool(found.get("fired")),
        success=success,
        tree_success=tree_success,
        unnoticed=tree_success and not verdict.success,
        attempts=int(found.get("grasps", 0)),
        pick_time_s=timing.charged_s if success else None,
        clock_pick_s=timing.clock_s if success else None,
        frames=timing.frames,
        plans=timing.plans,
        on_floor=verdict.on_floor,
        disturbed=verdict.disturbed,
        wrong_books=len(verdict.others_held),
        place=verdict.place,
        cause="" if success else cause_of(failures, result.reason, verdict, tree_success),
        reason=result.reason,
        position_error_m=round(entry.position_m - entry.true_position_m, 4),
        clock_s=result.clock_s,
        wall_s=result.wall_s,
    )
