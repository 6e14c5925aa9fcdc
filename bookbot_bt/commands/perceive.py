"""`bookbot perceive`: the books in a laser frame, as a table or JSON, with an overlay.

```
bookbot perceive --sensor sensor.yaml --laser laser.png [--scene scene.png] [--json]
                 [--overlay out.png] [--method fit|paper]
```
Bad input (a missing file, not an image, the wrong size for the sensor, no stripe) exits
with status 2 and a message naming the file.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "perceive", help="locate the books in a laser-slit frame (table, JSON, overlay)"
    )
    parser.add_argument("--sensor", default=None, help="sensor file (default: the shipped one)")
    parser.add_argument("--laser", required=True, help="8-bit grey frame with the laser on")
    parser.add_argument("--scene", default=None, help="the same view with the laser off")
    parser.add_argument("--json", action="store_true", help="print the books as JSON")
    parser.add_argument("--overlay", default=None, help="write the annotated frame here (PNG)")
    parser.add_argument("--method", choices=("fit", "paper"), default="fit")
    parser.set_defaults(handler=_handler)


#: What OpenCV's imwrite can write (the extension picks the format).
IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm")


def _fail(message: str) -> int:
    print(f"bookbot perceive: {message}", file=sys.stderr)
    return 2


def read_grey(path: str) -> Any:
    """An 8-bit grey image from a file; raises PerceptionError naming the file."""
    from pathlib import Path

    import cv2
    import numpy as np

    from bookbot_bt.perception import PerceptionError

    if not Path(path).is_file():
        raise PerceptionError("no such file", source=path)
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if image is None:
        raise PerceptionError("not an image OpenCV can read", source=path)
    if image.ndim == 3:
        code = cv2.COLOR_BGRA2GRAY if image.shape[2] == 4 else cv2.COLOR_BGR2GRAY
        image = cv2.cvtColor(image, code)
    if image.dtype != np.uint8:
        raise PerceptionError(f"expected an 8-bit image, got {image.dtype}", source=path)
    return image


#: Above this share of saturated pixels (>= 250) a frame's stripe cannot be trusted.
SATURATED_SHARE = 0.2
#: Below this share of columns holding the stripe, the view is mostly without it.
STRIPE_SHARE = 0.1


def frame_warnings(laser: Any, stripe_columns: int, books: int, name: str) -> list[str]:
    """What makes a result doubtful: a saturated frame, a short stripe, no books found."""
    import numpy as np

    warnings = []
    saturated = float(np.count_nonzero(laser >= 250)) / laser.size
    if saturated > SATURATED_SHARE:
        warnings.append(
            f"{name}: {saturated:.0%} of the frame is saturated; the stripe cannot be told "
            "from the scene (lower the exposure or the laser power)"
        )
    width = laser.shape[1]
    if stripe_columns < STRIPE_SHARE * width:
        warnings.append(
            f"{name}: the stripe shows in only {stripe_columns} of {width} columns "
            "(is the laser on and aimed at the shelf?)"
        )
    if books == 0:
        warnings.append(f"{name}: no books found in the stripe")
    return warnings


def _handler(args: argparse.Namespace) -> int:
    from bookbot_bt.commands.outputs import OutputError, check_output_file
    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import PerceptionError, SensorModel, analyse
    from bookbot_bt.perception.overlay import draw_overlay

    try:
        if args.overlay:
            check_output_file(args.overlay, IMAGE_EXTENSIONS)
    except OutputError as error:
        return _fail(f"--overlay: {error}")
    try:
        sensor = SensorModel.from_yaml(args.sensor or DATA_DIR / "sensor.yaml")
        laser = read_grey(args.laser)
        scene = read_grey(args.scene) if args.scene else None
        for path, image in ((args.laser, laser), (args.scene, scene)):
            if image is not None and image.shape != (sensor.height, sensor.width):
                raise PerceptionError(
                    f"the frame is {image.shape[1]} x {image.shape[0]} px; the sensor "
                    f"expects {sensor.width} x {sensor.height}",
                    source=path,
                )
        result = analyse(laser, sensor, scene, method=args.method)
    except PerceptionError as error:
        return _fail(str(error))
    if len(result.stripe) == 0:
        return _fail(f"{args.laser}: no laser stripe (no column reaches {sensor.threshold})")
    for warning in frame_warnings(laser, len(result.stripe), len(result.books), args.laser):
        print(f"bookbot perceive: warning: {warning}", file=sys.stderr)
    if args.overlay:
        import cv2

        image = draw_overlay(scene if scene is not None else laser, sensor, result)
        if not cv2.imwrite(args.overlay, image):
            return _fail(f"{args.overlay}: cannot write the overlay")
    books = list(result.books)
    if args.json:
        print(json.dumps({"books": [book.to_json() for book in books]}, indent=2))
        return 0
    print(f"{len(books)} book(s), left to right (camera frame, mm and degrees)")
    print(f"{'#':>3} {'y_left':>9} {'y_right':>9} {'spine_x':>9} {'thick':>7} {'lean':>7}  partial")
    for i, book in enumerate(books):
        print(
            f"{i:>3} {book.y_left * 1e3:9.1f} {book.y_right * 1e3:9.1f} {book.spine_x * 1e3:9.1f}"
            f" {book.thickness * 1e3:7.1f} {math.degrees(book.lean):7.1f}  "
            f"{'yes' if book.partial else 'no'}"
        )
    return 0
