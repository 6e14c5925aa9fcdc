"""Where a run's records go: a JSON-lines file, or channels (an MCAP file, Foxglove live).

The observer hands every sink the same records (header, tick, halt, end); channel sinks
also get the driver readings and camera frames, as Foxglove messages.
"""

from __future__ import annotations

import concurrent.futures
import logging
import threading
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol

from bookbot_bt.recording.channels import (
    BASE_TOPIC,
    BLACKBOARD_TOPIC,
    CAMERA_TOPIC,
    GRIPPER_TOPIC,
    JOINTS_TOPIC,
    OVERLAY_TOPIC,
    RECORD_TOPICS,
    ChannelSpec,
    base_message,
    channel_specs,
    joints_message,
    json_message,
    png_image_message,
    raw_image_message,
)
from bookbot_bt.recording.jsonl import JsonlWriter
from bookbot_bt.recording.values import to_json

LOGGER = logging.getLogger("bookbot.recording")


class Sink(Protocol):
    """What the observer writes to."""

    wants_readings: bool

    def record(self, record: Mapping[str, Any]) -> None: ...

    def readings(self, clock_s: float, drivers: Any) -> None: ...

    def frame(self, frame: Any) -> None: ...

    def close(self) -> None: ...


class JsonlSink:
    """The JSON-lines recording: records only."""

    wants_readings = False

    def __init__(self, path: str | Path) -> None:
        self._writer = JsonlWriter(path)

    def record(self, record: Mapping[str, Any]) -> None:
        self._writer.write(record)

    def readings(self, clock_s: float, drivers: Any) -> None:
        return None

    def frame(self, frame: Any) -> None:
        return None

    def close(self) -> None:
        self._writer.close()


class Backend(Protocol):
    def publish(self, spec: ChannelSpec, data: bytes, time_ns: int) -> None: ...

    def close(self) -> None: ...


class ChannelSink:
    """Records, readings and frames as messages on the channels of channels.py.

    Perception overlays are computed off the tick, in one worker thread, from each laser-on
    frame and the laser-off frame after it (``sensor_path``: the run's sensor file).
    """

    wants_readings = True

    def __init__(self, backend: Backend, sensor_path: Path | None = None) -> None:
        self.backend = backend
        self.specs = channel_specs()
        self.sensor_path = sensor_path
        self._lock = threading.Lock()
        self._statuses: dict[str, str] = {}
        self._clock_s = 0.0
        self._laser: Any = None
        self._worker: concurrent.futures.ThreadPoolExecutor | None = None
        self._failed: set[str] = set()

    def _publish(self, topic: str, data: bytes, clock_s: float) -> None:
        with self._lock:
            self.backend.publish(self.specs[topic], data, round(clock_s * 1e9))

    def record(self, record: Mapping[str, Any]) -> None:
        kind = str(record.get("type"))
        message = dict(to_json(record))
        if kind == "header":
            self._statuses = {node["id"]: "INVALID" for node in message["nodes"]}
        if kind == "tick":
            self._clock_s = float(message["clock_s"])
            for change in message.get("changes", []):
                self._statuses[change["id"]] = change["status"]
            message["statuses"] = dict(self._statuses)
            if message.get("writes"):
                writes = {"tick": message["tick"], "writes": message["writes"]}
                self._publish(BLACKBOARD_TOPIC, json_message(writes), self._clock_s)
        time_s = float(message.get("clock_s", self._clock_s) or 0.0)
        self._publish(RECORD_TOPICS[kind], json_message(message), time_s)

    def readings(self, clock_s: float, drivers: Any) -> None:
        """The joints, the base pose and the gripper, read through the drivers' interfaces."""
        self._read("arm", lambda: self._publish_joints(clock_s, drivers.arm))
        self._read("base", lambda: self._publish_base(clock_s, drivers.base.odometry()))
        self._read("gripper", lambda: self._publish_gripper(clock_s, drivers.gripper))

    def _publish_joints(self, clock_s: float, arm: Any) -> None:
        names = arm.joint_names  # a property of `Arm`
        data = joints_message(clock_s, tuple(names), tuple(arm.joint_positions()))
        self._publish(JOINTS_TOPIC, data, clock_s)

    def _publish_gripper(self, clock_s: float, gripper: Any) -> None:
        state = {"width_m": float(gripper.width()), "holding": bool(gripper.holding())}
        self._publish(GRIPPER_TOPIC, json_message(state), clock_s)

    def _publish_base(self, clock_s: float, pose: Any) -> None:
        self._publish(BASE_TOPIC, base_message(clock_s, pose.x, pose.y, pose.yaw), clock_s)

    def _read(self, device: str, action: Any) -> None:
        try:
            action()
        except Exception as error:  # a reading that fails must never stop the run
            if device not in self._failed:
                self._failed.add(device)
                LOGGER.warning("recording: cannot read the %s: %s", device, error)

    def frame(self, frame: Any) -> None:
        """A camera frame; a laser-off frame after a laser-on one also gets an overlay.

        Both are encoded in the worker thread, off the tick, in the order they came.
        """
        if self._worker is None:
            self._worker = concurrent.futures.ThreadPoolExecutor(1, "bookbot-images")
        self._worker.submit(self._image, frame)
        if frame.laser_on:
            self._laser = frame
        elif self._laser is not None and self.sensor_path is not None:
            laser, self._laser = self._laser, None
            self._worker.submit(self._overlay, laser, frame)

    def _image(self, frame: Any) -> None:
        try:
            stamp_s = float(frame.stamp_s)
            self._publish(CAMERA_TOPIC, raw_image_message(stamp_s, frame.image), stamp_s)
        except Exception as error:  # a picture for people: never fatal
            LOGGER.warning("recording: a camera frame was not recorded: %s", error)

    def _overlay(self, laser: Any, scene: Any) -> None:
        try:
            import cv2

            from bookbot_bt.perception import SensorModel, analyse
            from bookbot_bt.perception.overlay import draw_overlay

            assert self.sensor_path is not None
            sensor = SensorModel.from_yaml(self.sensor_path)
            result = analyse(laser.image, sensor, scene.image)
            ok, png = cv2.imencode(".png", draw_overlay(scene.image, sensor, result))
            if ok:
                stamp_s = float(scene.stamp_s)
                self._publish(OVERLAY_TOPIC, png_image_message(stamp_s, png.tobytes()), stamp_s)
        except Exception as error:  # an overlay is a picture for people: never fatal
            LOGGER.warning("recording: no perception overlay: %s", error)

    def close(self) -> None:
        if self._worker is not None:
            self._worker.shutdown(wait=True)
        self.backend.close()
