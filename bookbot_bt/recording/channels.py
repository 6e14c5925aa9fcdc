"""The channels a run publishes to MCAP files and to Foxglove (docs/recordings.md).

Tree and blackboard channels carry JSON described by a JSON Schema of ours; driver readings
and images use Foxglove's well-known schemas, protobuf-encoded by `foxglove-sdk`
(`foxglove.messages`), so that Foxglove's 3D, Image and Plot panels read them as they are.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from bookbot_bt.recording.values import RecordingError

HEADER_TOPIC = "/bookbot/header"
TREE_TOPIC = "/tree/state"
HALT_TOPIC = "/tree/halt"
END_TOPIC = "/tree/end"
BLACKBOARD_TOPIC = "/blackboard"
JOINTS_TOPIC = "/robot/joints"
BASE_TOPIC = "/robot/base_pose"
GRIPPER_TOPIC = "/robot/gripper"
CAMERA_TOPIC = "/camera/image"
OVERLAY_TOPIC = "/perception/overlay"

#: The JSON records of the JSON-lines format, by the topic that carries them in MCAP.
RECORD_TOPICS = {"header": HEADER_TOPIC, "tick": TREE_TOPIC, "halt": HALT_TOPIC, "end": END_TOPIC}


@dataclass(frozen=True)
class ChannelSpec:
    """A topic, its schema (name, encoding, bytes) and its message encoding."""

    topic: str
    schema_name: str
    schema_encoding: str
    schema_data: bytes
    message_encoding: str


def _json_schema(title: str, properties: Mapping[str, Any], required: Sequence[str]) -> bytes:
    schema = {"title": title, "type": "object", "properties": properties, "required": required}
    return json.dumps(schema).encode()


_JSON_CHANNELS: dict[str, tuple[str, dict[str, Any], list[str]]] = {
    HEADER_TOPIC: (
        "bookbot.RecordingHeader",
        {
            "format": {"type": "string"},
            "version": {"type": "integer"},
            "tree": {"type": "string"},
            "nodes": {"type": "array"},
        },
        ["format", "version", "tree", "nodes"],
    ),
    TREE_TOPIC: (
        "bookbot.TreeTick",
        {
            "tick": {"type": "integer"},
            "clock_s": {"type": "number"},
            "changes": {"type": "array"},
            "feedback": {"type": "object"},
            "visited": {"type": "array", "items": {"type": "string"}},
            "statuses": {"type": "object"},
            "writes": {"type": "object"},
        },
        ["tick", "clock_s"],
    ),
    HALT_TOPIC: (
        "bookbot.TreeHalt",
        {"tick": {"type": "integer"}, "reason": {"type": "string"}, "running": {"type": "array"}},
        ["tick"],
    ),
    END_TOPIC: (
        "bookbot.TreeEnd",
        {
            "result": {"type": "string"},
            "ticks": {"type": "integer"},
            "exit_code": {"type": "integer"},
        },
        ["result", "ticks"],
    ),
    BLACKBOARD_TOPIC: (
        "bookbot.BlackboardWrites",
        {"tick": {"type": "integer"}, "writes": {"type": "object"}},
        ["tick", "writes"],
    ),
    GRIPPER_TOPIC: (
        "bookbot.GripperState",
        {"width_m": {"type": "number"}, "holding": {"type": "boolean"}},
        ["width_m"],
    ),
}
_FOXGLOVE_CHANNELS = {
    JOINTS_TOPIC: "JointStates",
    BASE_TOPIC: "PoseInFrame",
    CAMERA_TOPIC: "RawImage",
    OVERLAY_TOPIC: "CompressedImage",
}


def channel_specs() -> dict[str, ChannelSpec]:
    """Every channel, by topic (needs `foxglove-sdk` for the well-known schemas)."""
    messages = foxglove_messages()
    specs = {
        topic: ChannelSpec(topic, name, "jsonschema", _json_schema(name, props, req), "json")
        for topic, (name, props, req) in _JSON_CHANNELS.items()
    }
    for topic, class_name in _FOXGLOVE_CHANNELS.items():
        schema = getattr(messages, class_name).get_schema()
        specs[topic] = ChannelSpec(topic, schema.name, schema.encoding, schema.data, "protobuf")
    return specs


def foxglove_messages() -> Any:
    """`foxglove.messages`, or a RecordingError saying how to install it."""
    try:
        import foxglove.messages
    except ImportError as error:
        raise RecordingError(
            "MCAP recordings and the Foxglove view need the `foxglove` extra: "
            "pip install 'bookbot-bt[foxglove]'"
        ) from error
    return foxglove.messages


def _stamp(messages: Any, clock_s: float) -> Any:
    sec = math.floor(clock_s)
    return messages.Timestamp(sec=int(sec), nsec=round((clock_s - sec) * 1e9) % 1_000_000_000)


def joints_message(clock_s: float, names: Sequence[str], positions: Sequence[float]) -> bytes:
    """foxglove.JointStates: the arm's joint positions (rad)."""
    m = foxglove_messages()
    joints = [
        m.JointState(name=n, position=float(p)) for n, p in zip(names, positions, strict=False)
    ]
    data: bytes = m.JointStates(timestamp=_stamp(m, clock_s), joints=joints).encode()
    return data


def base_message(clock_s: float, x_m: float, y_m: float, yaw_rad: float) -> bytes:
    """foxglove.PoseInFrame: the base's odometry in the `map` frame."""
    m = foxglove_messages()
    pose = m.Pose(
        position=m.Vector3(x=float(x_m), y=float(y_m), z=0.0),
        orientation=m.Quaternion(x=0.0, y=0.0, z=math.sin(yaw_rad / 2), w=math.cos(yaw_rad / 2)),
    )
    data: bytes = m.PoseInFrame(timestamp=_stamp(m, clock_s), frame_id="map", pose=pose).encode()
    return data


def raw_image_message(clock_s: float, image: Any, frame_id: str = "camera") -> bytes:
    """foxglove.RawImage of an 8-bit grey frame (mono8)."""
    m = foxglove_messages()
    height, width = int(image.shape[0]), int(image.shape[1])
    data: bytes = m.RawImage(
        timestamp=_stamp(m, clock_s),
        frame_id=frame_id,
        width=width,
        height=height,
        encoding="mono8",
        step=width,
        data=bytes(image.tobytes()),
    ).encode()
    return data


def png_image_message(clock_s: float, png: bytes, frame_id: str = "camera") -> bytes:
    """foxglove.CompressedImage holding PNG bytes."""
    m = foxglove_messages()
    data: bytes = m.CompressedImage(
        timestamp=_stamp(m, clock_s), frame_id=frame_id, data=png, format="png"
    ).encode()
    return data


def json_message(value: Mapping[str, Any]) -> bytes:
    return json.dumps(value, separators=(",", ":")).encode()
