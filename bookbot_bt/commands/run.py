"""`bookbot run NAME`: run a tree on the configured robot (default: the simulation)."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "run",
        help="run a tree (on the simulation unless --config says otherwise)",
        description="Run a tree by name or path. Exit status: 0 success, 1 failure, "
        "2 invalid tree/parameter/config, 124 run timeout, 130 interrupted.",
    )
    parser.add_argument("tree", metavar="NAME", help="tree name (trees/NAME.yaml) or path")
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a tree parameter (repeatable), checked against its declared type",
    )
    parser.add_argument("--config", metavar="robot.yaml", help="robot configuration")
    parser.add_argument("--rate", type=float, default=20.0, metavar="HZ", help="tick rate")
    parser.add_argument("--timeout", type=float, metavar="S", help="run time limit (clock s)")
    parser.add_argument("--record", metavar="FILE", help="write a JSON-lines recording")
    parser.add_argument("--seed", type=int, help="the simulation's seed")
    parser.add_argument(
        "--realtime", action="store_true", help="pace the simulated clock to the wall clock"
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--quiet", action="store_true", help="no live view or change lines, only the summary"
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.interrupt import EXIT_INTERRUPTED, Interrupt, Interrupted

    # From here to the summary a signal is noted, never lost: start-up checks it between
    # its steps (tree, config, each device), the runner at every tick; a late one cannot
    # kill the command before the summary and its exit status.
    interrupt = Interrupt()
    with interrupt.installed():
        try:
            return _run(args, interrupt)
        except Interrupted as error:
            print(f"bookbot: {error}; the devices opened were stopped", file=sys.stderr)
            return EXIT_INTERRUPTED


def _run(args: argparse.Namespace, interrupt: Any) -> int:
    from bookbot_bt.loader import parse_cli_params
    from bookbot_bt.runner import RunOptions, run_tree

    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s", stream=sys.stderr)
    interrupt.check("starting")
    params = parse_cli_params(args.tree, args.param)
    display = "quiet" if args.quiet or args.json else "auto"
    options = RunOptions(
        config_path=args.config,
        seed=args.seed,
        rate_hz=args.rate,
        timeout_s=args.timeout,
        record=args.record,
        realtime=args.realtime,
        display=display,
        interrupt=interrupt,
    )
    result = run_tree(args.tree, params, options)
    if args.json:
        print(json.dumps(result.as_json()))
    else:
        print(result.summary())
    return result.exit_code
