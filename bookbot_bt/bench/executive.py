"""`bookbot bench executive`: the executive's own costs, measured in one run.

- tick overhead: a 100-node tree of builtins loaded from YAML against the same tree built
  by hand from py_trees' own behaviours, each ticked N times, interleaved, medians compared;
- loading and validating every shipped tree;
- start-up of `bookbot --help` and `bookbot validate` in fresh processes, and whether
  OpenCV or Pinocchio got imported on the way;
- the wall time of each tick of `fetch_book` on the simulation at 20 Hz (the tree's tick
  only, not the simulated world's step nor the lockstep wait between ticks), over several
  seeds, stepped as fast as the machine allows and paced to the wall clock
  (``--realtime``): percentiles per run, and the wall time the world waited between ticks
  for work and frames due (``lockstep_wait_s``). Work done inside a tick (perception,
  planning, rendering) shows here; the target is p99 < 10 ms.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

GROUPS, PER_GROUP = 11, 8  # 1 root + 11 sequences + 88 leaves = 100 nodes


def _at_least(low: int) -> Any:
    """An argparse type: an integer >= ``low`` (else a usage error, exit status 2)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {value}")
        return value

    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--ticks", type=_at_least(1), default=10_000, help="ticks per measurement")
    parser.add_argument("--repeats", type=_at_least(1), default=5, help="interleaved repetitions")
    parser.add_argument(
        "--fetch-runs",
        type=_at_least(0),
        default=5,
        help="fetch_book runs (seeds 0..N-1) for tick times",
    )
    parser.add_argument(
        "--realtime-runs",
        type=_at_least(0),
        default=1,
        help="of those, how many also run paced to the wall clock (about 40 s each)",
    )


def _yaml_tree() -> str:
    groups = []
    for g in range(GROUPS):
        leaves = ", ".join("{success: {}}" for _ in range(PER_GROUP))
        groups.append(f"      - sequence: {{name: G{g}, memory: false, children: [{leaves}]}}")
    body = "\n".join(groups)
    return f"tree: bench100\nroot:\n  sequence:\n    memory: false\n    children:\n{body}\n"


def _hand_tree() -> Any:
    import py_trees

    root = py_trees.composites.Sequence("Sequence", memory=False)
    for g in range(GROUPS):
        group = py_trees.composites.Sequence(f"G{g}", memory=False)
        group.add_children([py_trees.behaviours.Success("Success") for _ in range(PER_GROUP)])
        root.add_child(group)
    return root


def _count(root: Any) -> int:
    return sum(1 for _ in root.iterate())


def _time_ticks(root: Any, ticks: int) -> float:
    start = time.perf_counter()
    for _ in range(ticks):
        root.tick_once()
    return time.perf_counter() - start


def _startup(args: list[str], repeats: int) -> tuple[float, list[str]]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "bookbot_bt.cli", *args],
            capture_output=True,
            check=False,
            timeout=60,
        )
        times.append(time.perf_counter() - start)
    probe = (
        "import sys\nfrom bookbot_bt import cli\ncli.build_parser()\n"
        "from bookbot_bt.loader import check_tree, available_trees\n"
        "[check_tree(n) for n in available_trees()]\n"
        "print(','.join(m for m in ('cv2', 'pinocchio', 'coal') if m in sys.modules))\n"
    )
    heavy = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=False, timeout=60
    ).stdout.strip()
    return statistics.median(times), [m for m in heavy.split(",") if m]


def _fetch_tick_times(runs: int, realtime: bool = False) -> list[dict[str, Any]]:
    """Tick-time percentiles of `fetch_book` on the simulation at 20 Hz, one entry per seed."""
    import io

    from bookbot_bt.runner import RunOptions, run_tree

    found = []
    for seed in range(runs):
        options = RunOptions(
            seed=seed, rate_hz=20.0, display="quiet", stream=io.StringIO(), realtime=realtime
        )
        result = run_tree("fetch_book", {}, options)
        stats = result.tick_stats
        assert stats is not None
        found.append(
            {
                "seed": seed,
                "realtime": realtime,
                "result": result.outcome,
                "lockstep_wait_s": round(result.lockstep_s, 4),
                **stats.as_json(),
            }
        )
    return found


def run(args: argparse.Namespace) -> int:
    from bookbot_bt.loader import available_trees, check_tree, load_tree

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench100.yaml"
        path.write_text(_yaml_tree())
        loaded = load_tree(str(path)).root
    hand = _hand_tree()
    assert _count(loaded) == _count(hand) == 100
    ours, theirs = [], []
    for _ in range(args.repeats):
        ours.append(_time_ticks(loaded, args.ticks))
        theirs.append(_time_ticks(hand, args.ticks))
    ratio = statistics.median(ours) / statistics.median(theirs)
    names = sorted(available_trees())
    load_times = []
    for _ in range(max(args.repeats, 5)):
        start = time.perf_counter()
        for name in names:
            check_tree(name)
        load_times.append(time.perf_counter() - start)
    help_s, _ = _startup(["--help"], args.repeats)
    validate_s, heavy = _startup(["validate"], args.repeats)
    fetch = _fetch_tick_times(args.fetch_runs)
    fetch += _fetch_tick_times(min(args.realtime_runs, args.fetch_runs), realtime=True)
    p99s = [float(run["p99_ms"]) for run in fetch]
    figures = {
        "nodes": 100,
        "ticks": args.ticks,
        "tick_loaded_s": statistics.median(ours),
        "tick_hand_built_s": statistics.median(theirs),
        "tick_overhead_ratio": ratio,
        "trees": len(names),
        "load_validate_all_s": statistics.median(load_times),
        "startup_help_s": help_s,
        "startup_validate_s": validate_s,
        "heavy_imports_at_startup": heavy,
        "fetch_book_ticks": fetch,  # stepped runs first, then the --realtime ones
        "fetch_book_tick_p99_ms_median": statistics.median(p99s) if p99s else None,
        "fetch_book_tick_p99_ms_worst": max(p99s) if p99s else None,
        "targets": {
            "tick_overhead_ratio": 1.2,
            "load_validate_all_s": 0.1,
            "startup_s": 0.3,
            "fetch_book_tick_p99_ms": 10.0,
        },
    }
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"tick overhead, 100 nodes x {args.ticks} ticks, median of {args.repeats}:")
    print(f"  loaded from YAML {figures['tick_loaded_s'] * 1e3:8.1f} ms")
    print(f"  built by hand    {figures['tick_hand_built_s'] * 1e3:8.1f} ms")
    print(f"  ratio            {ratio:8.3f}   (target <= 1.2)")
    load_ms = figures["load_validate_all_s"] * 1e3
    print(f"load + validate all {len(names)} shipped trees: {load_ms:.1f} ms   (target < 100 ms)")
    print(
        f"start-up: bookbot --help {help_s:.3f} s, bookbot validate {validate_s:.3f} s"
        "   (target < 0.3 s)"
    )
    print(f"heavy imports at start-up: {', '.join(heavy) or 'none'}")
    if fetch:
        print(f"fetch_book ticks at 20 Hz on the simulation, {len(fetch)} seeds (wall ms):")
        for entry in fetch:
            paced = "realtime" if entry["realtime"] else "stepped "
            print(
                f"  seed {entry['seed']} {paced}: {entry['result']:<7} {entry['count']:5d} ticks  "
                f"p50 {entry['p50_ms']:7.3f}  p90 {entry['p90_ms']:7.3f}  "
                f"p99 {entry['p99_ms']:8.3f}  max {entry['max_ms']:8.3f}  "
                f"lockstep {entry['lockstep_wait_s']:6.2f} s"
            )
        print(
            f"  p99: median {statistics.median(p99s):.3f} ms, worst {max(p99s):.3f} ms"
            "   (target < 10 ms)"
        )
        slowest = sorted(
            (
                (float(s["ms"]), str(s["node"]), entry["seed"])
                for entry in fetch
                for s in entry["slowest"]
            ),
            reverse=True,
        )[:5]
        print(
            "  slowest ticks: "
            + "; ".join(f"{ms:.0f} ms in {node} (seed {seed})" for ms, node, seed in slowest)
        )
    return 0
