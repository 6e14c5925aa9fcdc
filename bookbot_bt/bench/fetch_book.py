"""`bookbot bench fetch_book`: the fetch_book tree on freshly generated worlds, judged by them.

Each suite (`bookbot_bt.bench.suite`, files in ``bookbot_bt/bench/suites``) says what the
world is like and where targets are drawn. Each trial builds a new world from its own seed
(``--seed`` + trial number), draws a target from the world's truth, hands the tree only a
catalogue entry for it (shelf, board, a position along the board off by up to 0.15 m, an
approximate thickness; `bookbot_bt.bench.targets`), runs the tree, and judges the outcome
from the world at the end (`bookbot_bt.bench.judge`), never from what the tree believes.

Every suite runs twice on the same seeds: with verify+retry (the tree as shipped) and
without (one attempt, no check: ``attempts: 1`` and ``verify: false`` when the tree
declares them). ``--no-verify`` runs only the latter. A share of extra trials carries an
injected fault (`bookbot_bt.drivers.sim.faults`) that verification should catch.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from dataclasses import asdict
from typing import Any

from bookbot_bt.bench.report import render, summarise
from bookbot_bt.bench.suite import Suite, load_suite, suite_names
from bookbot_bt.bench.trial import TrialRecord, run_trial
from bookbot_bt.errors import BookbotError

#: One unit of work: suite, seed, verify on/off, injected fault kind, world override.
Work = tuple[Suite, int, bool, str, "str | None"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--suite",
        action="append",
        default=None,
        help=f"suite name ({', '.join(suite_names())}) or a suite .yaml file; repeat or"
        " separate by commas for several (default: paper)",
    )
    parser.add_argument("--trials", type=int, default=200, help="clean trials per suite (200)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first trial (0)")
    parser.add_argument(
        "--no-verify",
        action="store_true",
        help="only the baseline: one attempt, no verification, no recovery",
    )
    parser.add_argument(
        "--world",
        choices=("geometric", "physics", "both"),
        default=None,
        help="the world to run on (default: the suite's sim.world, geometric); both: every"
        " trial on each, side by side, with the trials where they disagree",
    )
    parser.add_argument(
        "--jobs", type=int, default=0, help="trials run in parallel (0 = one per CPU core)"
    )
    parser.add_argument("--records", action="store_true", help="with --json: every trial too")


def suites_of(args: argparse.Namespace) -> list[Suite]:
    """The suites named on the command line (ConfigError for a bad one)."""
    names = [n.strip() for arg in (args.suite or ["paper"]) for n in arg.split(",") if n.strip()]
    return [load_suite(name) for name in names]


def work_of(
    suites: Sequence[Suite], trials: int, seed: int, modes: Sequence[bool], world: str | None
) -> list[Work]:
    """Every trial to run: clean seeds, then the fault trials' own seeds, in each mode."""
    work: list[Work] = []
    for suite in suites:
        extra = round(suite.faults.share * trials) if suite.faults.kinds else 0
        for verify in modes:
            work += [(suite, seed + i, verify, "", world) for i in range(trials)]
            work += [
                (
                    suite,
                    seed + trials + j,
                    verify,
                    suite.faults.kinds[j % len(suite.faults.kinds)],
                    world,
                )
                for j in range(extra)
            ]
    return work


def run(args: argparse.Namespace) -> int:
    if args.trials < 1:
        print("bookbot bench fetch_book: --trials must be at least 1", file=sys.stderr)
        return 2
    try:
        suites = suites_of(args)
    except BookbotError as error:
        print(f"bookbot bench fetch_book: {error}", file=sys.stderr)
        return 2
    modes = [False] if args.no_verify else [True, False]
    jobs = args.jobs if args.jobs > 0 else (os.cpu_count() or 1)
    if args.world == "both":
        from bookbot_bt.bench.worlds import render_comparison, run_both

        figures = run_both(suites, args.trials, args.seed, modes, jobs)
        print(json.dumps(figures, indent=2) if args.json else render_comparison(figures))
        return 0
    work = work_of(suites, args.trials, args.seed, modes, args.world)
    records = run_work(work, jobs)
    results = []
    for suite in suites:
        for verify in modes:
            group = [r for r in records if r.suite == suite.name and r.verify == verify]
            results.append(summarise(group))
    if args.json:
        out: list[dict[str, Any]] = []
        for result in results:
            if args.records:
                result = {
                    **result,
                    "trial_results": [
                        asdict(r)
                        for r in records
                        if r.suite == result["suite"] and r.verify == result["verify"]
                    ],
                }
            out.append(result)
        print(json.dumps(out, indent=2))
    else:
        print(render(results))
    return 0


def run_work(work: Sequence[Work], jobs: int) -> list[TrialRecord]:
    """Run the trials, in parallel processes when ``jobs`` > 1; in the order given."""
    if jobs > 1 and len(work) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=min(jobs, len(work))) as pool:
            return list(pool.map(_one, work, chunksize=1))
    return [_one(item) for item in work]


def _one(item: Work) -> TrialRecord:
    suite, seed, verify, fault, world = item
    return run_trial(suite, seed, verify=verify, fault=fault, world=world)
