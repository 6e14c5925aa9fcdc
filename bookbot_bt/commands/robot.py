"""`bookbot robot show`: the robot's kinematic tree, or a picture of it in a pose.

```
bookbot robot show [--format txt|png] [-o FILE] [--urdf PATH]
                   [--pose home|zero|scan] [--arm-deg J1 .. J6] [--gripper-mm W]
                   [--base X Y YAW_DEG] [--view oblique|side|front|top]
```
``txt`` prints the joints (type, limits, velocity limits, placement), the frames and the
collision bodies; ``png`` draws the collision boxes and the hand, camera, laser and
gripper frames (x red, y green, z blue) in the chosen pose. Bad input exits with 2.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from bookbot_bt.commands.numbers import finite

POSES = ("home", "zero", "scan")
VIEWS = ("oblique", "side", "front", "top")


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("robot", help="show the robot's kinematic model")
    commands = parser.add_subparsers(dest="robot_command", metavar="COMMAND", required=True)
    show = commands.add_parser("show", help="print the kinematic tree or draw the robot")
    show.add_argument("--format", choices=("txt", "png"), default="txt")
    show.add_argument("-o", "--output", default=None, help="write here (png default: robot.png)")
    show.add_argument("--urdf", default=None, help="another robot description (default: shipped)")
    show.add_argument("--pose", choices=POSES, default="home", help="named pose to draw")
    show.add_argument(
        "--arm-deg",
        type=finite(-720, 720),
        nargs=6,
        default=None,
        metavar="J",
        help="the six arm angles in degrees (overrides --pose)",
    )
    show.add_argument(
        "--gripper-mm", type=finite(0, 1000), default=30.0, help="gripper opening (mm)"
    )
    show.add_argument(
        "--base",
        type=finite(-1e6, 1e6),
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("X_M", "Y_M", "YAW_DEG"),
        help="the base's pose",
    )
    show.add_argument("--view", choices=VIEWS, default="oblique")
    show.set_defaults(handler=_show)


def _fail(message: str) -> int:
    print(f"bookbot robot show: {message}", file=sys.stderr)
    return 2


def _show(args: argparse.Namespace) -> int:
    from bookbot_bt.errors import ConfigError
    from bookbot_bt.kinematics import Robot
    from bookbot_bt.kinematics.describe import describe

    try:
        robot = Robot.load(args.urdf)
    except ConfigError as error:
        return _fail(str(error))
    if args.format == "txt":
        text = describe(robot)
        if args.output:
            try:
                with open(args.output, "w", encoding="utf-8") as out:
                    out.write(text)
            except OSError as error:
                return _fail(f"{args.output}: {error.strerror}")
        else:
            sys.stdout.write(text)
        return 0
    return _png(robot, args)


def _png(robot: Any, args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bookbot_bt.kinematics import HOME_ARM, NoIKSolution, ShelfModel, plan_scan_pose
    from bookbot_bt.kinematics.drawing import draw

    width_m = args.gripper_mm / 1000.0
    if not 0.0 <= width_m <= robot.max_gripper_opening_m + 1e-12:
        return _fail(
            f"--gripper-mm {args.gripper_mm:g} is outside 0 to "
            f"{robot.max_gripper_opening_m * 1000:.0f} mm"
        )
    base = (args.base[0], args.base[1], math.radians(args.base[2]))
    obstacles: tuple[Any, ...] = ()
    if args.arm_deg is not None:
        arm = tuple(math.radians(v) for v in args.arm_deg)
        q = robot.configuration(base, arm, width_m)
        if not robot.within_limits(q):
            names = [
                f"{name} ({math.degrees(q[robot.index(name)]):.0f} deg)"
                for name in robot.arm_joint_names
                if not robot.lower_limits[robot.index(name)]
                <= q[robot.index(name)]
                <= robot.upper_limits[robot.index(name)]
            ]
            return _fail(f"beyond the joint limits: {', '.join(names)}")
    elif args.pose == "scan":
        from bookbot_bt.kinematics import shelf_frame
        from bookbot_bt.kinematics.scan import BASE_STANDOFF_M

        # A board 0.7 m high on the robot's left, where plan_scan_pose puts the base.
        x = base[0] - BASE_STANDOFF_M * math.sin(base[2])
        y = base[1] + BASE_STANDOFF_M * math.cos(base[2])
        T = shelf_frame(x, y, base[2] + math.pi / 2, 0.7)
        try:
            scan = plan_scan_pose(robot, T, move_base=True)
        except NoIKSolution as error:
            return _fail(str(error))
        q = robot.with_joints(scan.q, finger_left=width_m / 2, finger_right=width_m / 2)
        obstacles = ShelfModel.board(T, clearance_m=0.35).boxes
    else:
        arm = HOME_ARM if args.pose == "home" else (0.0,) * 6
        q = robot.configuration(base, arm, width_m)
    image = draw(robot, np.asarray(q), view=args.view, obstacles=obstacles)
    path = args.output or "robot.png"
    if not cv2.imwrite(path, image):
        return _fail(f"cannot write {path}")
    print(path)
    return 0
