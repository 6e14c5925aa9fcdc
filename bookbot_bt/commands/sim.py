"""`bookbot sim render`: look at the simulated library: camera frames and a top-down view.

``bookbot sim render [--seed N] [--shelf ID] [--board N] -o DIR`` drives the simulated
robot from its start along the route graph to the shelf, puts the camera in the scan pose
(the kinematics package's `plan_scan_pose`) and writes ``laser_on.png``, ``laser_off.png``
(the frames the camera gives there), ``library.png`` (the library from above with the
robot and the path it drove) and ``books.json`` (the true poses of the board's books).

``bookbot sim render --record run.jsonl --at 120 --at 300 -o DIR`` re-runs a recorded
simulated run (the simulation is deterministic: same tree, parameters, seed and tick rate
give the same run) up to each tick and writes ``tick_0120_laser_on.png``,
``..._laser_off.png``, ``..._library.png`` and ``..._truth.json`` as things stood there.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from bookbot_bt.commands.numbers import MAX_SEED, finite, whole


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "sim",
        help="look at the simulated library (camera frames, top-down view)",
        description="Tools for the simulated library and robot.",
    )
    actions = parser.add_subparsers(dest="sim_action", metavar="ACTION", required=True)
    render = actions.add_parser(
        "render",
        help="write the camera frames at a shelf's scan pose and a top-down picture",
        description="Drive to a shelf along the route graph, take the laser on and off "
        "frames from the scan pose and draw the library from above. Exit status: 0 done, "
        "1 the scan pose cannot be reached, 2 bad input.",
    )
    render.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    render.add_argument(
        "--seed", type=whole(0, MAX_SEED), help="the simulation's seed (default: the config's)"
    )
    render.add_argument("--shelf", metavar="ID", help="shelf id (default: the map's first)")
    render.add_argument(
        "--board", type=whole(0, 1000), default=0, metavar="N", help="board, 0 = lowest"
    )
    render.add_argument(
        "--y-m",
        type=finite(-1000, 1000),
        default=0.0,
        metavar="Y",
        help="camera position along the shelf, m",
    )
    render.add_argument("--config", metavar="robot.yaml", help="robot configuration")
    render.add_argument(
        "--record",
        metavar="FILE",
        help="instead: re-run a recorded simulated run (same tree, parameters, seed, rate) "
        "and render its frames at the ticks given with --at",
    )
    render.add_argument(
        "--at",
        type=whole(0, 10**9),
        action="append",
        default=[],
        metavar="TICK",
        help="a tick of --record",
    )
    render.set_defaults(handler=handle_render)


def handle_render(args: argparse.Namespace) -> int:
    from bookbot_bt.commands.outputs import OutputError, check_output_dir

    try:
        check_output_dir(args.output)  # before the minutes of simulation, not after
    except OutputError as error:
        print(f"bookbot: -o: {error}", file=sys.stderr)
        return 2
    if args.record:
        return _render_recording(args)
    if args.at:
        print("bookbot: --at needs --record", file=sys.stderr)
        return 2
    return _render_shelf(args)


def _render_shelf(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.interfaces import Pose2D
    from bookbot_bt.drivers.sim import build_world
    from bookbot_bt.drivers.sim.geometry import invert
    from bookbot_bt.drivers.sim.topdown import draw_library
    from bookbot_bt.kinematics import NoIKSolution
    from bookbot_bt.kinematics.scan import plan_scan_pose

    if args.seed is not None and args.seed < 0:
        print("bookbot: --seed must not be negative", file=sys.stderr)
        return 2
    config = load_config(args.config)
    if args.seed is not None:
        config = config.with_sim(seed=args.seed)
    world = build_world(config)
    library = world.library
    shelf = library.shelf(args.shelf) if args.shelf else next(iter(library.shelves.values()))
    shelf.board(args.board)  # LibraryError (exit 2) for a board that is not there
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)

    stand = library.stand_pose(shelf.id, y_m=args.y_m)
    world.base.follow_path(library.route(world.base.odometry(), stand))
    while world.base.status().running and world.now_s < 600.0:
        world.step_to(world.now_s + 0.05)
    T_world_shelf = shelf.T_world_shelf(args.board)
    try:
        here = world.base.true_pose
        scan = plan_scan_pose(
            world.robot, T_world_shelf, y_m=args.y_m, base=(here.x, here.y, here.yaw)
        )
    except NoIKSolution as error:
        print(f"bookbot: no scan pose for {shelf.id}/{args.board}: {error}", file=sys.stderr)
        return 1
    world.place_robot(Pose2D(*scan.base), scan.arm)
    world.laser.set(True)
    laser_on = world.camera.capture()
    world.laser.set(False)
    laser_off = world.camera.capture()
    cv2.imwrite(str(out / "laser_on.png"), laser_on.image)
    cv2.imwrite(str(out / "laser_off.png"), laser_off.image)
    cv2.imwrite(str(out / "library.png"), draw_library(world))

    T_world_camera = world.hand()["camera"]
    T_shelf_camera = invert(T_world_shelf) @ T_world_camera
    books = []
    for book in world.board_books(shelf.id, args.board):
        T = book.T_shelf_book
        books.append(
            {
                "id": book.id,
                "y_left_mm": round(float(T[1, 3] + book.thickness_m / 2) * 1e3, 2),
                "spine_x_mm": round(float(T[0, 3]) * 1e3, 2),
                "thickness_mm": round(book.thickness_m * 1e3, 2),
                "height_mm": round(book.height_m * 1e3, 1),
                "lean_deg": round(math.degrees(math.atan2(T[1, 2], T[2, 2])), 2),
            }
        )
    summary = {
        "seed": world.settings.seed,
        "shelf": shelf.id,
        "board": args.board,
        "clock_s": round(world.now_s, 2),
        "base": [round(v, 4) for v in (scan.base[0], scan.base[1], scan.base[2])],
        "T_shelf_camera": np.round(T_shelf_camera, 5).tolist(),
        "books": books,
    }
    (out / "books.json").write_text(json.dumps(summary, indent=2) + "\n")
    for name in ("laser_on.png", "laser_off.png", "library.png", "books.json"):
        print(out / name)
    print(
        f"{shelf.id}/{args.board}: {len(books)} books, seed {world.settings.seed}, "
        f"drove {world.base.travelled_m:.2f} m in {world.now_s:.1f} s of clock"
    )
    return 0


def _render_recording(args: argparse.Namespace) -> int:
    import hashlib

    import cv2

    from bookbot_bt.config import load_config
    from bookbot_bt.drivers.sim.topdown import draw_library
    from bookbot_bt.loader import resolve_tree
    from bookbot_bt.record import read_recording
    from bookbot_bt.runner import RunOptions, run_tree

    recording = read_recording(args.record)
    header = recording.header
    if header.get("seed") is None:
        print(f"bookbot: {args.record}: not a simulated run (no seed)", file=sys.stderr)
        return 2
    last = (
        int(recording.end["ticks"])
        if recording.end
        else max((int(t["tick"]) for t in recording.ticks), default=0)
    )
    ticks = sorted(set(args.at))
    if not ticks or ticks[0] < 1 or ticks[-1] > last:
        print(f"bookbot: give --at ticks between 1 and {last}", file=sys.stderr)
        return 2
    tree = str(header["tree"])
    text = resolve_tree(tree).read_text()
    if hashlib.sha256(text.encode()).hexdigest() != header.get("sha256"):
        print(f"bookbot: warning: {tree} changed since the recording", file=sys.stderr)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    config = load_config(args.config).with_sim(seed=int(header["seed"]))
    for tick in ticks:
        captured: dict[str, Any] = {}

        def keep(drivers: Any, _blackboard: Any, captured: dict[str, Any] = captured) -> None:
            world = drivers.world
            laser, plain = world.camera.render_pair(world.hand()["camera"])
            captured.update(laser=laser, plain=plain, top=draw_library(world), truth=world.truth())

        run_tree(
            tree,
            dict(header.get("parameters", {})),
            RunOptions(
                config=config,
                rate_hz=float(header.get("rate_hz", 20.0)),
                display="quiet",
                max_ticks=tick,
                on_finish=keep,
            ),
        )
        stem = out / f"tick_{tick:04d}"
        cv2.imwrite(f"{stem}_laser_on.png", captured["laser"])
        cv2.imwrite(f"{stem}_laser_off.png", captured["plain"])
        cv2.imwrite(f"{stem}_library.png", captured["top"])
        truth = captured["truth"]
        summary = {
            "tick": tick,
            "clock_s": round(truth.time_s, 3),
            "base": [
                round(truth.base_pose.x, 4),
                round(truth.base_pose.y, 4),
                round(truth.base_pose.yaw, 4),
            ],
            "in_gripper": [b.id for b in truth.in_gripper],
            "holding": truth.holding,
            "on_floor": [b.id for b in truth.on_floor],
            "events": list(truth.events),
        }
        Path(f"{stem}_truth.json").write_text(json.dumps(summary, indent=2) + "\n")
        print(f"{stem}_*.png, {stem}_truth.json (clock {truth.time_s:.2f} s)")
    return 0
