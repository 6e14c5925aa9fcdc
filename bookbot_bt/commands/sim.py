"""`bookbot sim render`: look at the simulated library: camera frames and a top-down view.

``bookbot sim render [--seed N] [--shelf ID] [--board N] -o DIR`` drives the simulated
robot from its start along the route graph to the shelf, puts the camera in the scan pose
(the kinematics package's `plan_scan_pose`) and writes ``laser_on.png``, ``laser_off.png``
(the frames the camera gives there), ``library.png`` (the library from above with the
robot and the path it drove) and ``books.json`` (the true poses of the board's books).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any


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
    render.add_argument("--seed", type=int, help="the simulation's seed (default: the config's)")
    render.add_argument("--shelf", metavar="ID", help="shelf id (default: the map's first)")
    render.add_argument("--board", type=int, default=0, metavar="N", help="board, 0 = lowest")
    render.add_argument(
        "--y-m", type=float, default=0.0, metavar="Y", help="camera position along the shelf, m"
    )
    render.add_argument("--config", metavar="robot.yaml", help="robot configuration")
    render.set_defaults(handler=handle_render)


def handle_render(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bookbot_bt.config import load_config
    from bookbot_bt.kinematics import NoIKSolution
    from bookbot_bt.kinematics.scan import plan_scan_pose
    from drivers.interfaces import Pose2D
    from drivers.sim import build_world
    from drivers.sim.geometry import invert
    from drivers.sim.topdown import draw_library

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
