"""`bookbot bench executive`: the executive's own costs, measured in one run.

- tick overhead: a 100-node tree of builtins loaded from YAML against the same tree built
  by hand from py_trees' own behaviours, each ticked N times, interleaved, medians compared;
- loading and validating every shipped tree;
- start-up of `bookbot --help` and `bookbot validate` in fresh processes, and whether
  OpenCV or Pinocchio got imported on the way.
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


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--ticks", type=int, default=10_000, help="ticks per measurement")
    parser.add_argument("--repeats", type=int, default=5, help="interleaved repetitions")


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
        "targets": {"tick_overhead_ratio": 1.2, "load_validate_all_s": 0.1, "startup_s": 0.3},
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
    return 0
