"""The hand camera through OpenCV's ``cv2.VideoCapture``: grey frames with their time.

URLs: ``camera://0`` (device index), ``camera:///dev/video0`` (device path),
``file:///data/shelf.avi`` or a bare path (a recording), ``rtsp://``/``http://`` (a
stream). ``exposure`` is applied where the device allows it (`exposure_applied` says
whether it did); a camera that cannot be opened or read raises `DriverError`.

Frames never block a tick (`Camera.request`). A live source (a device or a stream) is
drained by the driver's own grab thread, which keeps the newest frame and answers each
request with the first frame read after it (a frame that waited in the device's buffer
from before the request is never handed out as a new one). A recording is read on
demand, one frame per request, in a reader thread, so no frame of it is skipped.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any
from urllib.parse import urlsplit

import numpy as np

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import Camera, Frame, FrameRequest, LaserProjector
from bookbot_bt.drivers.params import Params

CAMERA_KEYS = ("width", "height", "exposure", "fps")

#: After a failed read the grab thread waits this long before it tries again (s).
RETRY_S = 0.02


def capture_source(url: str) -> int | str:
    """What ``cv2.VideoCapture`` opens for a camera URL."""
    if url.startswith("camera://"):
        rest = url[len("camera://") :]
        return int(rest) if rest.isdigit() else urlsplit(url).path
    if url.startswith("file://"):
        return urlsplit(url).path
    return url


def is_live(source: int | str) -> bool:
    """Whether a capture source is a device or a stream (else a recording, read on demand)."""
    if isinstance(source, int):
        return True
    return source.startswith(("/dev/", "rtsp://", "rtsps://", "http://", "https://", "udp://"))


class OpenCVCamera(Camera):
    """A `Camera` on a ``cv2.VideoCapture``; ``grab_thread`` None: for live sources."""

    def __init__(
        self,
        source: int | str,
        *,
        clock: Clock | None = None,
        width: int | None = None,
        height: int | None = None,
        exposure: float | None = None,
        fps: float | None = None,
        grab_thread: bool | None = None,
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
        self._lock = threading.Lock()
        self._waiting: list[Future[Frame]] = []  # requests the grab thread answers
        self._closed = threading.Event()
        self._reader: ThreadPoolExecutor | None = None
        self._grabber: threading.Thread | None = None
        if grab_thread if grab_thread is not None else is_live(source):
            self._grabber = threading.Thread(
                target=self._grab_loop, name=f"bookbot-camera-{source}", daemon=True
            )
            self._grabber.start()
        else:
            self._reader = ThreadPoolExecutor(1, thread_name_prefix="bookbot-camera")

    def attach_laser(self, laser: LaserProjector) -> None:
        """Record the laser's state in each frame (`Frame.laser_on`)."""
        self.laser = laser

    def request(self) -> FrameRequest:
        future: Future[Frame] = Future()
        with self._lock:
            if self._capture is None:
                raise DriverError(f"camera {self.source!r} is closed", device="camera")
            if self._reader is not None:
                return FrameRequest(self._reader.submit(self._read))
            self._waiting.append(future)  # answered by the next frame the thread reads
        return FrameRequest(future)

    def capture(self) -> Frame:
        return self.request().result(self.capture_timeout_s)

    def _read(self) -> Frame:
        """Read one frame (in the reader or grab thread), stamped when it was read."""
        import cv2

        capture = self._capture
        if capture is None:
            raise DriverError(f"camera {self.source!r} is closed", device="camera")
        ok, image = capture.read()
        stamp = self.clock.now()
        if not ok or image is None:
            raise DriverError(f"camera {self.source!r} gave no frame", device="camera")
        if image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        grey = np.ascontiguousarray(image, dtype=np.uint8)
        grey.setflags(write=False)
        return Frame(grey, stamp, self.laser.is_on() if self.laser is not None else False)

    def _grab_loop(self) -> None:
        """Drain the device: each frame read answers the requests made before the read."""
        while not self._closed.is_set():
            with self._lock:
                asked, self._waiting = self._waiting, []
            try:
                frame = self._read()
            except DriverError as error:
                for future in asked:
                    if future.set_running_or_notify_cancel():
                        future.set_exception(error)
                self._closed.wait(RETRY_S)
                continue
            for future in asked:
                if future.set_running_or_notify_cancel():
                    future.set_result(frame)

    def close(self) -> None:
        self._closed.set()
        if self._grabber is not None:
            self._grabber.join(timeout=2.0)
        if self._reader is not None:
            self._reader.shutdown(wait=True, cancel_futures=True)
        with self._lock:
            capture, self._capture = self._capture, None
            waiting, self._waiting = self._waiting, []
        for future in waiting:
            if future.set_running_or_notify_cancel():
                future.set_exception(
                    DriverError(f"camera {self.source!r} is closed", device="camera")
                )
        if capture is not None:
            capture.release()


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
