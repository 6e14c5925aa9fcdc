"""`bookbot bench NAME`: the benchmarks that measure the speed and accuracy targets.

Each benchmark is a module of `bookbot_bt.bench` with ``add_arguments(parser)`` and
``run(args) -> int``; it prints a table, or JSON with ``--json``.
"""

from __future__ import annotations

import argparse
import importlib
from typing import Any

#: Benchmark modules of `bookbot_bt.bench`, with their one-line help.
BENCHMARKS = {
    "executive": "tick overhead against hand-built py_trees, loading time, start-up time",
    "perception": "accuracy and speed of locate_books on rendered shelves",
    "kinematics": "IK solve time and success rate, time to plan an extraction",
    "drivers": "Dynamixel sync-read round trip through the emulator, codec throughput",
    "fetch_book": "success rate and pick time of the fetch_book tree on the simulation",
    "serve": "request-to-delivered time and API latency under concurrent readers",
}


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("bench", help="run a benchmark and print its figures")
    names = parser.add_subparsers(dest="benchmark", metavar="NAME", required=True)
    for name, help_text in BENCHMARKS.items():
        try:
            module = importlib.import_module(f"bookbot_bt.bench.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"bookbot_bt.bench.{name}":
                raise
            continue
        sub = names.add_parser(name, help=help_text)
        sub.add_argument("--json", action="store_true", help="print the figures as JSON")
        sub.set_defaults(handler=_handler, bench_module=name)
        module.add_arguments(sub)


def _handler(args: argparse.Namespace) -> int:
    module = importlib.import_module(f"bookbot_bt.bench.{args.bench_module}")
    status: int = module.run(args)
    return status
