"""The hand camera through OpenCV's ``cv2.VideoCapture``: grey frames with their time.

URLs: ``camera://0`` (device index), ``camera:///dev/video0`` (device path),
``file:///data/shelf.avi`` or a bare path (a recording), ``rtsp://``/``http://`` (a
stream). ``exposure`` is applied where the device allows it (`exposure_applied` says
whether it did); a camera that cannot be opened or read raises `DriverError`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any
from urllib.parse import urlsplit

import numpy as np

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import Camera, Frame, LaserProjector
from bookbot_bt.drivers.params import Params

CAMERA_KEYS = ("width", "height", "exposure", "fps")


def capture_source(url: str) -> int | str:
    """What ``cv2.VideoCapture`` opens for a camera URL."""
    if url.startswith("camera://"):
        rest = url[len("camera://") :]
        return int(rest) if rest.isdigit() else urlsplit(url).path
    if url.startswith("file://"):
        return urlsplit(url).path
    return url


class OpenCVCamera(Camera):
    """A `Camera` on a ``cv2.VideoCapture``."""

    def __init__(
        self,
        source: int | str,
        *,
        clock: Clock | None = None,
        width: int | None = None,
        height: int | None = None,
        exposure: float | None = None,
        fps: float | None = None,
    ) -> None:
        import cv2

        self.source = source
        self.clock: Clock = clock if clock is not None else WallClock()
        self.laser: LaserProjector | None = None
        capture = cv2.VideoCapture(source)
        if not capture.isOpened():
            capture.release()
            raise DriverError(f"cannot open camera {source!r} (is it connected?)", device="camera")
        for prop, value in (
            (cv2.CAP_PROP_FRAME_WIDTH, width),
            (cv2.CAP_PROP_FRAME_HEIGHT, height),
            (cv2.CAP_PROP_FPS, fps),
        ):
            if value is not None:
                capture.set(prop, float(value))
        self.exposure_applied = False
        if exposure is not None:
            capture.set(cv2.CAP_PROP_AUTO_EXPOSURE, 0.25)  # V4L2: manual exposure
            self.exposure_applied = bool(capture.set(cv2.CAP_PROP_EXPOSURE, exposure))
        self._capture: Any = capture

    def attach_laser(self, laser: LaserProjector) -> None:
        """Record the laser's state in each frame (`Frame.laser_on`)."""
        self.laser = laser

    def capture(self) -> Frame:
        import cv2

        if self._capture is None:
            raise DriverError(f"camera {self.source!r} is closed", device="camera")
        ok, image = self._capture.read()
        stamp = self.clock.now()
        if not ok or image is None:
            raise DriverError(f"camera {self.source!r} gave no frame", device="camera")
        if image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        grey = np.ascontiguousarray(image, dtype=np.uint8)
        grey.setflags(write=False)
        return Frame(grey, stamp, self.laser.is_on() if self.laser is not None else False)

    def close(self) -> None:
        if self._capture is not None:
            self._capture.release()
            self._capture = None


def check_camera_params(params: Mapping[str, Any], *, source: str = "") -> Params:
    """Check a ``devices.camera`` section without opening the camera."""
    p = Params(params, prefix="devices.camera", source=source)
    p.reject_unknown(CAMERA_KEYS)
    p.integer("width", 0, min_value=0, max_value=16384)
    p.integer("height", 0, min_value=0, max_value=16384)
    for key in ("exposure", "fps"):
        p.optional_number(key)
    return p


def camera_from_params(
    url: str, params: Mapping[str, Any], *, source: str = "", clock: Clock | None = None
) -> Camera:
    """The camera a ``devices.camera`` section names (docs/drivers.md)."""
    p = check_camera_params(params, source=source)
    width = p.integer("width", 0, min_value=0) or None
    height = p.integer("height", 0, min_value=0) or None
    if url.startswith("emulator://"):
        from bookbot_bt.drivers.emulators.camera import PatternCamera

        return PatternCamera(clock=clock, width=width or 512, height=height or 440)
    return OpenCVCamera(
        capture_source(url),
        clock=clock,
        width=width,
        height=height,
        exposure=p.optional_number("exposure"),
        fps=p.optional_number("fps"),
    )
