"""MCAP recordings (`--record run.mcap`), written and read with the `mcap` library.

The records of the JSON-lines format travel on /bookbot/header and /tree/* as JSON, so a
replay reads both formats alike; the other channels are for Foxglove (channels.py).
"""

from __future__ import annotations

import io
import logging
from pathlib import Path
from typing import IO, Any

from bookbot_bt.recording.channels import RECORD_TOPICS, ChannelSpec
from bookbot_bt.recording.jsonl import assemble, decode_json
from bookbot_bt.recording.model import Recording
from bookbot_bt.recording.values import RecordingError

LOGGER = logging.getLogger("bookbot.recording")
MAGIC = b"\x89MCAP0\r\n"
#: Chunks are written when this full; a run killed mid-chunk loses at most this much.
CHUNK_SIZE_B = 256 * 1024


class McapBackend:
    """Writes messages to an MCAP file, registering each channel on first use."""

    def __init__(self, path: str | Path) -> None:
        try:
            from mcap.writer import Writer
        except ImportError as error:
            raise RecordingError(
                "MCAP recordings need the `foxglove` extra: pip install 'bookbot-bt[foxglove]'"
            ) from error
        self.path = Path(path)
        try:
            self._file: IO[bytes] = self.path.open("wb")
        except OSError as error:
            raise RecordingError(
                f"{self.path}: cannot write the recording: {error.strerror}"
            ) from error
        self._writer = Writer(self._file, chunk_size=CHUNK_SIZE_B)
        self._writer.start(profile="", library="bookbot-bt")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence = 0
        self._closed = False

    def publish(self, spec: ChannelSpec, data: bytes, time_ns: int) -> None:
        if self._closed:
            return
        channel = self._channels.get(spec.topic)
        if channel is None:
            schema = self._schemas.get(spec.schema_name)
            if schema is None:
                schema = self._writer.register_schema(
                    spec.schema_name, spec.schema_encoding, spec.schema_data
                )
                self._schemas[spec.schema_name] = schema
            channel = self._writer.register_channel(spec.topic, spec.message_encoding, schema)
            self._channels[spec.topic] = channel
        self._sequence += 1
        self._writer.add_message(channel, max(time_ns, 0), data, max(time_ns, 0), self._sequence)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()


def read_mcap(file: Path, data: bytes) -> Recording:
    """Check and read an MCAP recording; a file cut short keeps what was complete."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    topics = {topic: kind for kind, topic in RECORD_TOPICS.items()}
    channels: dict[int, str] = {}
    records: list[tuple[str, Any]] = []
    warnings: list[str] = []
    count = 0
    try:
        for item in StreamReader(io.BytesIO(data), record_size_limit=len(data)).records:
            if isinstance(item, Channel):
                channels[item.id] = item.topic
            elif isinstance(item, Message) and channels.get(item.channel_id) in topics:
                count += 1
                topic = channels[item.channel_id]
                where = f"{file}: message {count} on {topic}"
                records.append((where, decode_json(where, item.data)))
    except RecordingError:
        raise
    except Exception as error:  # a foreign parser over untrusted bytes: report, never crash
        if not records:
            raise RecordingError(f"{file}: not a readable MCAP file: {_reason(error)}") from None
        warning = f"{file}: the file is cut short after message {count} ({_reason(error)})"
        LOGGER.warning("%s", warning)
        warnings.append(warning)
    if not records:
        raise RecordingError(f"{file}: an MCAP file without a bookbot recording (no header)")
    return assemble(records, tuple(warnings))


def _reason(error: Exception) -> str:
    return f"{type(error).__name__}: {error}"[:200]


def is_mcap(data: bytes) -> bool:
    return data.startswith(MAGIC)
