"""`bookbot devices check --config robot.yaml`: ping every device and print a table.

One row per servo, wheel axis, laser and camera: id, model, firmware, present position
and errors. Exit status 0 when every device answered without an error, 1 otherwise, 2 for
a configuration that cannot be read (the message names the file and key).
"""

from __future__ import annotations

import argparse
import json
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("devices", help="check the robot's devices")
    actions = parser.add_subparsers(dest="devices_action", metavar="ACTION", required=True)
    check = actions.add_parser(
        "check", help="ping every device and print id, model, firmware, position, errors"
    )
    check.add_argument(
        "--config", default=None, help="robot configuration (default: the shipped simulation)"
    )
    check.add_argument("--json", action="store_true", help="print the rows as JSON")
    check.set_defaults(handler=run_check)


def run_check(args: argparse.Namespace) -> int:
    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.check import check_devices, format_table
    from bookbot_bt.drivers.validate import validate_devices

    config = load_config(args.config)
    validate_devices(config)  # the validation `run` applies: a config it refuses exits 2
    rows = check_devices(config)
    if args.json:
        print(json.dumps([row.as_dict() for row in rows], indent=2))
    else:
        print(format_table(rows))
    failed = [row for row in rows if not row.ok]
    if failed and not args.json:
        print(f"{len(failed)} of {len(rows)} devices reported errors")
    return 1 if failed else 0
