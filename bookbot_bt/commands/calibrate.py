"""`bookbot calibrate camera|laser`: write the sensor file from calibration frames.

```
bookbot calibrate camera IMAGES... --board 9x6 --square-mm 25 -o sensor.yaml [--sensor base.yaml]
bookbot calibrate laser --sensor sensor.yaml FRAMES... --distance-mm D... [-o out.yaml]
```
`camera` prints the rms reprojection error and each image's, names the images where the
board was not found, and writes the camera part of the sensor file (the laser part comes
from ``--sensor``, else from the output file if it exists, else the shipped file).
`laser` fits the laser plane to frames of a flat board perpendicular to the optical axis,
one distance per frame (a FRAME may be ``laser.png,scene.png`` to give its laser-off
twin), and writes the plane (with D and L when it has that form); without ``-o`` it
prints the file.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from bookbot_bt.commands.numbers import finite


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("calibrate", help="calibrate the camera or the laser plane")
    kinds = parser.add_subparsers(dest="kind", metavar="KIND", required=True)
    camera = kinds.add_parser("camera", help="intrinsics and distortion from chessboard images")
    camera.add_argument("images", nargs="+", help="grey chessboard images")
    camera.add_argument("--board", default="9x6", help="inner corners, COLSxROWS (default 9x6)")
    camera.add_argument(
        "--square-mm",
        type=finite(0, 1000, low_open=True),
        default=25.0,
        help="square size (mm), in (0, 1000]",
    )
    camera.add_argument("-o", "--output", required=True, help="sensor file to write")
    camera.add_argument("--sensor", default=None, help="sensor file whose laser part to keep")
    camera.set_defaults(handler=_camera)
    laser = kinds.add_parser("laser", help="the laser plane from flat boards at known distances")
    laser.add_argument("frames", nargs="+", help="laser frames (LASER or LASER,SCENE)")
    laser.add_argument("--sensor", required=True, help="the sensor file (camera part used)")
    laser.add_argument(
        "--distance-mm",
        type=finite(0, 10_000, low_open=True),
        nargs="+",
        required=True,
        help="board distance per frame (mm), in (0, 10000]",
    )
    laser.add_argument("-o", "--output", default=None, help="sensor file to write (default: print)")
    laser.set_defaults(handler=_laser)


#: The most inner corners a chessboard may have each way (OpenCV's search grows with it).
MAX_BOARD_CORNERS = 100
SENSOR_EXTENSIONS = (".yaml", ".yml")


def _output(path: str | None) -> str | None:
    """The message for an output that cannot be written, checked before any work."""
    from bookbot_bt.commands.outputs import OutputError, check_output_file

    if path is None:
        return None
    try:
        check_output_file(path, SENSOR_EXTENSIONS)
    except OutputError as error:
        return f"-o: {error}"
    return None


#: A laser baseline D outside this range (m) is no projector on a hand: the fit is wrong.
BASELINE_RANGE_M = (0.005, 1.0)


def _duplicates(images: list[tuple[str, Any]]) -> str | None:
    """The message for two inputs with the same pixels (the same view twice adds nothing)."""
    import hashlib

    seen: dict[str, str] = {}
    for name, image in images:
        digest = hashlib.sha256(image.tobytes() + str(image.shape).encode()).hexdigest()
        if digest in seen:
            return f"{name} is the same image as {seen[digest]}; give each view once"
        seen[digest] = name
    return None


def _fail(message: str) -> int:
    print(f"bookbot calibrate: {message}", file=sys.stderr)
    return 2


def _board(text: str) -> tuple[int, int] | None:
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and 2 <= int(p) <= MAX_BOARD_CORNERS for p in parts):
        return None
    return int(parts[0]), int(parts[1])


def _camera(args: argparse.Namespace) -> int:
    from bookbot_bt.commands.perceive import read_grey
    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import PerceptionError, SensorModel, dump_sensor
    from bookbot_bt.perception.calibration import calibrate_camera, with_camera

    board = _board(args.board)
    if board is None:
        return _fail(
            f"--board: expected COLSxROWS inner corners (2..{MAX_BOARD_CORNERS} each) such as "
            f"9x6, got {args.board!r}"
        )
    problem = _output(args.output)
    if problem:
        return _fail(problem)
    if not args.square_mm > 0:
        return _fail("--square-mm: expected a positive size")
    try:
        base_path = args.sensor or (
            args.output if Path(args.output).is_file() else DATA_DIR / "sensor.yaml"
        )
        base = SensorModel.from_yaml(base_path)
        images = [(path, read_grey(path)) for path in args.images]
        same = _duplicates(images)
        if same:
            return _fail(same)
        result = calibrate_camera(images, board=board, square_m=args.square_mm / 1000)
    except PerceptionError as error:
        return _fail(str(error))
    for name in result.rejected:
        print(f"bookbot calibrate: {name}: board not found, image not used", file=sys.stderr)
    K = result.camera_matrix
    print(f"rms reprojection error: {result.rms_px:.3f} px over {len(result.per_image_px)} images")
    for name, err in result.per_image_px:
        print(f"  {err:7.3f} px  {name}")
    print(f"fx {K[0, 0]:.2f}  fy {K[1, 1]:.2f}  cx {K[0, 2]:.2f}  cy {K[1, 2]:.2f}")
    print("dist_coeffs " + " ".join(f"{v:.5f}" for v in result.dist_coeffs))
    Path(args.output).write_text(dump_sensor(with_camera(base, result)))
    print(f"wrote {args.output}")
    return 0


def _laser(args: argparse.Namespace) -> int:
    from bookbot_bt.commands.perceive import read_grey
    from bookbot_bt.perception import PerceptionError, SensorModel, dump_sensor
    from bookbot_bt.perception.calibration import calibrate_laser, with_laser
    from bookbot_bt.perception.frames_check import check_frame

    if len(args.distance_mm) != len(args.frames):
        return _fail(
            f"--distance-mm: {len(args.distance_mm)} distance(s) for {len(args.frames)} frame(s)"
        )
    problem = _output(args.output)
    if problem:
        return _fail(problem)
    try:
        sensor = SensorModel.from_yaml(args.sensor)
        frames = []
        for item, distance_mm in zip(args.frames, args.distance_mm, strict=True):
            laser_path, _, scene_path = item.partition(",")
            laser = check_frame(read_grey(laser_path), sensor, laser_path)
            scene = check_frame(read_grey(scene_path), sensor, scene_path) if scene_path else None
            frames.append((laser_path, laser, scene, distance_mm / 1000))
        same = _duplicates([(frame[0], frame[1]) for frame in frames])
        if same:
            return _fail(same)
        result = calibrate_laser(sensor, frames)
    except PerceptionError as error:
        return _fail(str(error))
    low, high = BASELINE_RANGE_M
    if result.baseline_m is not None and not low <= result.baseline_m <= high:
        return _fail(
            f"the fitted plane gives a baseline D = {result.baseline_m * 1e3:.1f} mm, outside "
            f"{low * 1e3:g}..{high * 1e3:g} mm: not a physical projector (check --distance-mm "
            "and that each frame shows a flat board)"
        )
    n = result.normal
    offset_mm, rms_mm = result.offset_m * 1e3, result.rms_m * 1e3
    print(f"laser plane: normal ({n[0]:.5f}, {n[1]:.5f}, {n[2]:.5f}), offset {offset_mm:.3f} mm")
    print(f"rms distance of {result.points} stripe points to the plane: {rms_mm:.3f} mm")
    if result.baseline_m is not None and result.tilt_rad is not None:
        print(f"D = {result.baseline_m * 1e3:.2f} mm, L = {math.degrees(result.tilt_rad):.3f} deg")
    text = dump_sensor(with_laser(sensor, result))
    if args.output:
        Path(args.output).write_text(text)
        print(f"wrote {args.output}")
    else:
        print(text, end="")
    return 0
