"""Seeing the camera's frames as the skills take them, through the drivers' interfaces."""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable
from typing import Any

from bookbot_bt.drivers.interfaces import Camera, DriverSet, Frame, FrameRequest, GoalStatus

LOGGER = logging.getLogger("bookbot.recording")


class TappedCamera(Camera):
    """A camera that hands each captured frame to ``on_frame`` too (never failing a capture)."""

    def __init__(self, camera: Camera, on_frame: Callable[[Frame], None]) -> None:
        self.inner = camera
        self.name = camera.name
        self.on_frame = on_frame

    def capture(self) -> Frame:
        frame = self.inner.capture()
        self.tap(frame)
        return frame

    def request(self) -> FrameRequest:
        """The inner camera's request; its frame is tapped when the skill takes it (in the
        tick's thread, in the order the skills took them)."""
        request = self.inner.request()
        request.on_result(self.tap)
        return request

    def tap(self, frame: Frame) -> None:
        try:
            self.on_frame(frame)
        except Exception as error:  # a recording problem must not fail the skill
            LOGGER.warning("recording: a camera frame was not recorded: %s", error)

    def status(self) -> GoalStatus:
        return self.inner.status()

    def stop(self) -> None:
        self.inner.stop()

    def close(self) -> None:
        self.inner.close()

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)


def tap_camera(drivers: Any, on_frame: Callable[[Frame], None]) -> Any:
    """A copy of the DriverSet whose camera also reports its frames (others: unchanged)."""
    if not isinstance(drivers, DriverSet):
        return drivers
    return dataclasses.replace(drivers, camera=TappedCamera(drivers.camera, on_frame))
