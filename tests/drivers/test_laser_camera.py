"""The laser (RTS line, GPIO file) and the OpenCV camera (a recording, a missing device)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.camera import OpenCVCamera, camera_from_params, capture_source
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.laser import GpioLaser, RtsLaser, laser_from_params
from bookbot_bt.errors import ConfigError


def rts(laser: RtsLaser) -> bool:
    """The RTS line now (a call, so that each assert reads it afresh)."""
    return bool(laser.port.rts)


def test_rts_laser_starts_off_and_follows_set() -> None:
    laser = RtsLaser("loop://")
    assert not rts(laser) and not laser.is_on()
    laser.set(True)
    assert rts(laser) and laser.is_on()
    laser.close()


def test_active_low_rts_inverts_the_line() -> None:
    laser = laser_from_params("loop://", {"active_high": False})
    assert isinstance(laser, RtsLaser)
    assert rts(laser)  # high line = off
    laser.set(True)
    assert not rts(laser)
    laser.close()


def test_gpio_laser_writes_the_value_file(tmp_path: Path) -> None:
    value = tmp_path / "value"
    value.write_text("1\n")
    laser = laser_from_params(f"gpio://{value}", {})
    assert isinstance(laser, GpioLaser) and value.read_text() == "0\n"
    laser.set(True)
    assert value.read_text() == "1\n" and laser.is_on()
    laser.close()
    assert value.read_text() == "0\n"


def test_missing_gpio_file_and_bad_line_are_errors(tmp_path: Path) -> None:
    with pytest.raises(DriverError, match="no GPIO"):
        GpioLaser(tmp_path / "absent")
    with pytest.raises(ConfigError) as caught:
        laser_from_params("loop://", {"line": "dtr"}, source="robot.yaml")
    assert caught.value.key == "devices.laser.line"


def test_capture_sources() -> None:
    assert capture_source("camera://0") == 0
    assert capture_source("camera:///dev/video2") == "/dev/video2"
    assert capture_source("file:///data/a.avi") == "/data/a.avi"
    assert capture_source("rtsp://cam/1") == "rtsp://cam/1"


def test_camera_reads_grey_frames_of_a_recording(tmp_path: Path) -> None:
    path = tmp_path / "shelf.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), 10.0, (64, 48))
    for level in (40, 120, 200):
        writer.write(np.full((48, 64, 3), level, dtype=np.uint8))
    writer.release()
    clock = SimClock(3.5)
    camera = camera_from_params(f"file://{path}", {}, clock=clock)
    frames = [camera.capture() for _ in range(3)]
    assert all(f.image.shape == (48, 64) and f.image.dtype == np.uint8 for f in frames)
    assert [int(round(float(f.image.mean()), -1)) for f in frames] == [40, 120, 200]
    assert frames[0].stamp_s == 3.5 and not frames[0].image.flags.writeable
    with pytest.raises(DriverError, match="no frame"):
        camera.capture()
    camera.close()


def test_missing_camera_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(DriverError, match="cannot open camera"):
        OpenCVCamera(str(tmp_path / "nothing.avi"))
