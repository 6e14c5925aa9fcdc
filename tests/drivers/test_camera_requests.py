"""The OpenCV camera answers frame requests off the caller's thread: a grab thread for a
live source (a request gets the first frame read after it), a reader for a recording."""

from __future__ import annotations

import threading

import cv2
import numpy as np
import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.camera import OpenCVCamera, is_live
from bookbot_bt.drivers.errors import DriverError


class GatedCapture:
    """A stand-in for ``cv2.VideoCapture``: each read waits for the test to allow it and
    gives frame 0, 1, 2, ... (every pixel that number)."""

    def __init__(self, source: object) -> None:
        self.allowed = threading.Semaphore(0)
        self.reading = threading.Semaphore(0)
        self.count = 0

    def isOpened(self) -> bool:
        return True

    def set(self, prop: int, value: float) -> bool:
        return False

    def read(self) -> tuple[bool, np.ndarray]:
        self.reading.release()
        if not self.allowed.acquire(timeout=10.0):
            return False, np.zeros(0)
        frame = np.full((4, 6, 3), self.count, dtype=np.uint8)
        self.count += 1
        return True, frame

    def release(self) -> None:
        self.allowed.release(100)


@pytest.fixture
def gated(monkeypatch: pytest.MonkeyPatch) -> list[GatedCapture]:
    made: list[GatedCapture] = []

    def make(source: object) -> GatedCapture:
        made.append(GatedCapture(source))
        return made[-1]

    monkeypatch.setattr(cv2, "VideoCapture", make)
    return made


def test_live_sources_get_a_grab_thread() -> None:
    assert is_live(0) and is_live("/dev/video0") and is_live("rtsp://cam/1")
    assert not is_live("/data/shelf.avi")


def test_a_live_request_returns_at_once_and_gets_a_frame_read_after_it(
    gated: list[GatedCapture],
) -> None:
    camera = OpenCVCamera(0, clock=SimClock(2.0))
    (device,) = gated
    assert device.reading.acquire(timeout=10.0)  # the grab thread is inside a read
    request = camera.request()
    assert not request.done()
    device.allowed.release()  # frame 0: its read began before the request
    assert device.reading.acquire(timeout=10.0)
    assert not request.done()
    device.allowed.release()  # frame 1: read after the request
    frame = request.result(10.0)
    assert int(frame.image[0, 0]) == 1 and frame.image.shape == (4, 6)
    assert frame.stamp_s == 2.0
    device.allowed.release(100)  # let the thread's next read end so that close() joins it
    camera.close()
    with pytest.raises(DriverError, match="closed"):
        camera.request()


def test_a_recording_is_read_on_demand_off_the_callers_thread(
    gated: list[GatedCapture],
) -> None:
    camera = OpenCVCamera("/data/shelf.avi", clock=SimClock())
    (device,) = gated
    first, second = camera.request(), camera.request()
    assert device.reading.acquire(timeout=10.0)
    assert not first.done() and not second.done()
    device.allowed.release(2)
    assert int(first.result(10.0).image[0, 0]) == 0  # every frame of it, in order
    assert int(second.result(10.0).image[0, 0]) == 1
    camera.close()
