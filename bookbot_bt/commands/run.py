"""`bookbot run NAME`: run a tree on the configured robot (default: the simulation)."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any

from bookbot_bt.commands.numbers import MAX_RATE_HZ, MAX_SEED, MAX_TIMEOUT_S, finite, whole

LOG_LEVELS = ("debug", "info", "warning", "error", "critical")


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
    parser.add_argument(
        "--rate",
        type=finite(0, MAX_RATE_HZ, low_open=True),
        default=20.0,
        metavar="HZ",
        help=f"tick rate, in (0, {MAX_RATE_HZ:g}]",
    )
    parser.add_argument(
        "--timeout",
        type=finite(0, MAX_TIMEOUT_S, low_open=True),
        metavar="S",
        help="run time limit (clock s), > 0",
    )
    parser.add_argument(
        "--record",
        metavar="FILE",
        help="write a recording: MCAP for a name ending in .mcap, else JSON lines "
        "(docs/recordings.md); never onto a file the run reads or a non-recording",
    )
    parser.add_argument(
        "--force", action="store_true", help="let --record overwrite whatever FILE is"
    )
    parser.add_argument(
        "--foxglove",
        nargs="?",
        type=_port,
        const=8765,
        default=None,
        metavar="PORT",
        help="serve the run live to Foxglove on ws://127.0.0.1:PORT (default 8765)",
    )
    parser.add_argument(
        "--seed", type=whole(0, MAX_SEED), help=f"the simulation's seed, 0..{MAX_SEED}"
    )
    parser.add_argument(
        "--realtime", action="store_true", help="pace the simulated clock to the wall clock"
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--quiet",
        action="store_true",
        help="no live view, change lines or log messages below errors; only the summary",
    )
    parser.add_argument(
        "--log-level",
        choices=LOG_LEVELS,
        type=str.lower,
        default=None,
        help="the least serious log messages shown (default info; with --quiet, error)",
    )
    parser.set_defaults(handler=handle)


def _port(text: str) -> int:
    """A TCP port, 0 (any free one) to 65535."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, got {text!r}") from None
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 0 to 65535, got {port}")
    return port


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
    from bookbot_bt.recording.streams import GuardedStream
    from bookbot_bt.runner import RunOptions, run_tree

    level = args.log_level or ("error" if args.quiet else "info")
    logging.basicConfig(level=level.upper(), format="%(name)s: %(message)s", stream=sys.stderr)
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
        record_force=args.force,
        foxglove_port=args.foxglove,
    )
    result = run_tree(args.tree, params, options)
    out = GuardedStream(sys.stdout)  # a closed or full stdout loses the line, not the status
    out.write((json.dumps(result.as_json()) if args.json else result.summary()) + "\n")
    out.flush()
    return result.exit_code
