"""`bookbot bench fetch_book`: the fetch_book tree on freshly generated simulated shelves.

Each trial builds a new world from its own seed (``--seed`` + trial number), picks a
target book on the board from the world's ground truth, and runs the tree with the book
given by its shelf position. The outcome is judged by the simulated world at the end of
the run (where the target is, what the gripper holds, what lies on the floor), never by
what the tree believes. ``--no-verify`` runs the baseline instead: one attempt, no
verification, no recovery (the paper's sequence as it stands).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import sys
import tempfile
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

#: The baseline tree: fetch_book's own steps and settings, once, without the check and the
#: retry (and so without the recovery between attempts).
BASELINE_TREE = """\
tree: fetch_book_once
description: The baseline of the benchmark; one attempt, no verification, no recovery.
parameters:
  shelf: {type: str, default: A1}
  board: {type: int, default: 1}
  position_m: {type: float, default: 0.0}
  y_m: {type: float, default: 0.0}
root:
  sequence:
    name: Fetch book once
    children:
      - navigate: {name: Drive to shelf, shelf: $shelf, y_m: $y_m, distance_m: 0.85}
      - scan_shelf: {name: Scan, board: $board, closer_m: 0.19, attempt: true}
      - locate_spine: {name: Locate spine, by: position, position_m: $position_m}
      - align_hand: {name: Align hand}
      - open_gripper: {name: Open gripper}
      - swing_down: {name: Swing down}
      - grasp: {name: Grasp}
      - extract: {name: Extract}
      - subtree: {tree: carry_to_desk}
"""

#: Height above the board where the target's spine position is taken (the scan's stripe).
SPINE_HEIGHT_M = 0.11

#: Targets are chosen this far inside the board's ends, so the view holds them whole.
END_MARGIN_M = 0.12


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=200, help="number of trials (200)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first trial (0)")
    parser.add_argument(
        "--no-verify",
        action="store_true",
        help="the baseline: one attempt, no verification, no recovery",
    )
    parser.add_argument("--shelf", default="B1", help="shelf to fetch from (B1)")
    parser.add_argument("--board", type=int, default=1, help="board of the shelf (1)")
    parser.add_argument(
        "--jobs", type=int, default=0, help="trials run in parallel (0 = one per CPU core)"
    )
    parser.add_argument("--timeout", type=float, default=400.0, help="clock limit per trial (s)")


@dataclass(frozen=True)
class Trial:
    """One trial's result, judged by the simulated world."""

    seed: int
    target: str
    success: bool
    tree_success: bool
    attempts: int
    pick_time_s: float | None
    wall_s: float
    clock_s: float
    cause: str
    unnoticed: bool
    on_floor: int
    attempt_failures: tuple[str, ...] = ()


def run(args: argparse.Namespace) -> int:
    if args.trials < 1:
        print("bookbot bench fetch_book: --trials must be at least 1", file=sys.stderr)
        return 2
    seeds = [args.seed + i for i in range(args.trials)]
    jobs = args.jobs if args.jobs > 0 else (os.cpu_count() or 1)
    with tempfile.TemporaryDirectory(prefix="bookbot-bench-") as folder:
        baseline = Path(folder) / "fetch_book_once.yaml"
        baseline.write_text(BASELINE_TREE)
        tree = str(baseline) if args.no_verify else "fetch_book"
        work = [(tree, seed, args.shelf, args.board, args.timeout) for seed in seeds]
        if jobs > 1 and len(work) > 1:
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(max_workers=min(jobs, len(work))) as pool:
                trials = list(pool.map(_trial_star, work, chunksize=1))
        else:
            trials = [_trial_star(item) for item in work]
    figures = summarise(trials, verified=not args.no_verify)
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        print(render(figures))
    return 0


def _trial_star(item: tuple[str, int, str, int, float]) -> Trial:
    return trial(*item)


def trial(tree: str, seed: int, shelf: str, board: int, timeout_s: float) -> Trial:
    """Run one trial on a world made from ``seed`` and judge it by the world."""
    import logging

    from bookbot_bt.runner import RunOptions, run_tree

    logging.getLogger("bookbot").setLevel(logging.CRITICAL)
    target_id, y_m = choose_target(seed, shelf, board)
    judged: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Mapping[str, Any]) -> None:
        judged.update(judge(drivers.world, target_id))

    params: dict[str, Any] = {"shelf": shelf, "board": board, "position_m": y_m, "y_m": y_m}
    if not tree.endswith(".yaml"):
        params["by"] = "position"
    with tempfile.TemporaryDirectory(prefix="bookbot-trial-") as folder:
        record = Path(folder) / "run.jsonl"
        options = RunOptions(
            seed=seed, timeout_s=timeout_s, display="quiet", on_finish=on_finish, record=record
        )
        result = run_tree(tree, params, options)
        failures = skill_failures(record)
    board_state = result.blackboard
    tree_success = result.exit_code == 0
    held_right = bool(judged.get("target_in_gripper")) and not judged.get("others_in_gripper")
    on_floor = int(judged.get("on_floor", 0))
    success = tree_success and held_right and on_floor == 0
    unnoticed = tree_success and not success
    end_key = "/fetch/verified_s" if not tree.endswith(".yaml") else "/fetch/extracted_s"
    arrived, done = board_state.get("/nav/arrived_s"), board_state.get(end_key)
    pick = float(done) - float(arrived) if success and arrived is not None and done else None
    attempts = int(board_state.get("/fetch/attempts", 0) or 0)
    return Trial(
        seed=seed,
        target=target_id,
        success=success,
        tree_success=tree_success,
        attempts=attempts,
        pick_time_s=pick,
        wall_s=result.wall_s,
        clock_s=result.clock_s,
        cause=""
        if success
        else cause_of(failures[-1] if failures else result.reason, judged, tree_success),
        attempt_failures=tuple(_generic(f) for f in failures),
        unnoticed=unnoticed,
        on_floor=on_floor,
    )


def skill_failures(path: Path) -> list[str]:
    """ "Node: reason" of every skill that failed during a recorded run, in order."""
    from bookbot_bt.record import read_recording
    from bookbot_bt.registry import load_registry

    recording = read_recording(path)
    registry = load_registry()
    skills = {
        str(node["id"]): str(node["name"])
        for node in recording.nodes
        if node.get("kind") in registry
        and not registry.skill_class(str(node["kind"])).__module__.startswith(
            "bookbot_bt.skills.builtin"
        )
    }
    feedback: dict[str, str] = {}
    out = []
    for tick in recording.ticks:
        feedback.update({str(k): str(v) for k, v in (tick.get("feedback") or {}).items()})
        for change in tick.get("changes") or ():
            node = str(change.get("id"))
            if change.get("status") == "FAILURE" and node in skills:
                out.append(f"{skills[node]}: {feedback.get(node, '')}")
    return out


def _generic(reason: str) -> str:
    """A reason without its numbers, so that like failures count together."""
    text = re.sub(r"\([^)]*\)", "", reason)
    text = re.sub(r"[-+]?\d+(\.\d+)?", "N", text)
    return re.sub(r"\s+", " ", text).strip()


def choose_target(seed: int, shelf_id: str, board: int) -> tuple[str, float]:
    """A book of the world of ``seed`` and the shelf y of its spine at the stripe's height."""
    import numpy as np

    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.sim.books import board_books
    from bookbot_bt.drivers.sim.geometry import extent_at
    from bookbot_bt.drivers.sim.settings import SimSettings
    from bookbot_bt.library import LibraryMap

    config = load_config(None).with_sim(seed=seed)
    library = LibraryMap.load(config.library_path)
    shelf = library.shelf(shelf_id)
    settings = SimSettings.from_mapping(config.sim, source=config.source)
    books = board_books(shelf, board, settings)
    half = shelf.length_m / 2.0 - END_MARGIN_M
    candidates = []
    for book in books:
        low, high = extent_at(book.section(), np.array([SPINE_HEIGHT_M]))
        centre = 0.5 * (float(low[0]) + float(high[0]))
        if math.isfinite(centre) and abs(centre) <= half:
            candidates.append((book.id, centre))
    if not candidates:
        raise RuntimeError(f"seed {seed}: no book on {shelf_id}/{board} to fetch")
    rng = np.random.default_rng([seed, 7])
    return candidates[int(rng.integers(len(candidates)))]


def judge(world: Any, target_id: str) -> dict[str, Any]:
    """The ground truth at the end of a run: where the target is, what the hand holds."""
    truth = world.truth()
    target = truth.books.get(target_id)
    held = [book.id for book in truth.in_gripper]
    return {
        "target_place": target.place if target is not None else "missing",
        "target_moved_m": float(target.displacement_m) if target is not None else 0.0,
        "target_in_gripper": target_id in held,
        "others_in_gripper": [book_id for book_id in held if book_id != target_id],
        "on_floor": len(truth.on_floor),
        "events": list(truth.events),
    }


def cause_of(reason: str, judged: Mapping[str, Any], tree_success: bool) -> str:
    """A short cause: what the world shows, and for a failure the skill that gave up."""
    if judged.get("on_floor"):
        place = "book on the floor"
    elif judged.get("others_in_gripper"):
        place = "wrong book in the gripper"
    elif judged.get("target_in_gripper"):
        place = "target in the gripper"
    elif judged.get("target_moved_m", 0.0) > 0.001:
        place = "target pushed, on the shelf"
    else:
        place = "target on the shelf"
    if tree_success:
        return f"unnoticed: {place}"
    return f"{_generic(reason)} [{place}]" if reason else f"no reason [{place}]"


def _percentile(values: Sequence[float], q: float) -> float | None:
    if not values:
        return None
    ordered = sorted(values)
    k = (len(ordered) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def summarise(trials: Sequence[Trial], *, verified: bool) -> dict[str, Any]:
    """The figures of the issue, from the judged trials."""
    n = len(trials)
    successes = [t for t in trials if t.success]
    picks = [t.pick_time_s for t in successes if t.pick_time_s is not None]
    histogram = Counter(t.attempts for t in successes)
    causes = Counter(t.cause for t in trials if not t.success)
    attempt_causes = Counter(cause for t in trials for cause in t.attempt_failures)
    return {
        "tree": "fetch_book" if verified else "fetch_book_once (no verify, no retry)",
        "trials": n,
        "success_rate": round(len(successes) / n, 4),
        "first_attempt_success_rate": round(sum(1 for t in successes if t.attempts == 1) / n, 4),
        "attempts_histogram": {str(k): histogram[k] for k in sorted(histogram)},
        "failure_causes": dict(causes.most_common()),
        "failed_attempt_causes": dict(attempt_causes.most_common()),
        "unnoticed_failures": sum(1 for t in trials if t.unnoticed),
        "books_on_floor": sum(t.on_floor for t in trials),
        "median_pick_time_s": _round(statistics.median(picks) if picks else None),
        "p95_pick_time_s": _round(_percentile(picks, 0.95)),
        "median_clock_s": _round(statistics.median(t.clock_s for t in trials)),
        "median_wall_s": _round(statistics.median(t.wall_s for t in trials)),
        "failed_seeds": [t.seed for t in trials if not t.success],
        "trial_results": [asdict(t) for t in trials],
    }


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, 3)


def render(figures: Mapping[str, Any]) -> str:
    """The figures as a table."""
    lines = [f"bench fetch_book: {figures['tree']}, {figures['trials']} trials"]
    rows = [
        ("success rate", f"{figures['success_rate']:.1%}"),
        ("first-attempt success", f"{figures['first_attempt_success_rate']:.1%}"),
        ("attempts (successes)", json.dumps(figures["attempts_histogram"])),
        ("unnoticed wrong/dropped", str(figures["unnoticed_failures"])),
        ("books on the floor", str(figures["books_on_floor"])),
        ("median pick time", _seconds(figures["median_pick_time_s"])),
        ("p95 pick time", _seconds(figures["p95_pick_time_s"])),
        ("median clock per trial", _seconds(figures["median_clock_s"])),
        ("median wall per trial", _seconds(figures["median_wall_s"])),
    ]
    width = max(len(name) for name, _ in rows)
    lines += [f"  {name:<{width}}  {value}" for name, value in rows]
    for key, title in (
        ("failure_causes", "failed trials, by cause (last failure, and the world's state)"),
        ("failed_attempt_causes", "failed attempts (all trials), by the skill that noticed"),
    ):
        if figures[key]:
            lines.append(f"  {title}:")
            lines += [f"    {count:4d}  {cause}" for cause, count in figures[key].items()]
    return "\n".join(lines)


def _seconds(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f} s"
