"""`bookbot run NAME --foxglove [PORT]`: the recording's channels served live to Foxglove.

`foxglove-sdk`'s WebSocket server (the foxglove.websocket.v1 protocol), bound to 127.0.0.1
unless told otherwise; connect Foxglove to ws://127.0.0.1:PORT.
"""

from __future__ import annotations

import logging
from typing import Any

from bookbot_bt.recording.channels import ChannelSpec
from bookbot_bt.recording.values import RecordingError

LOGGER = logging.getLogger("bookbot.recording")
DEFAULT_PORT = 8765


class LiveBackend:
    """Publishes channel messages through a Foxglove WebSocket server of its own."""

    def __init__(self, port: int = DEFAULT_PORT, host: str = "127.0.0.1") -> None:
        try:
            import foxglove
        except ImportError as error:
            raise RecordingError(
                "--foxglove needs the `foxglove` extra: pip install 'bookbot-bt[foxglove]'"
            ) from error
        self._foxglove = foxglove
        self._context = foxglove.Context()
        try:
            self.server = foxglove.start_server(
                name="bookbot", host=host, port=port, context=self._context
            )
        except Exception as error:  # the SDK raises its own error types for bind failures
            raise RecordingError(f"--foxglove: cannot serve on {host}:{port}: {error}") from error
        self.host = host
        self.port = int(self.server.port)
        self._channels: dict[str, Any] = {}
        LOGGER.info("Foxglove: open ws://%s:%d", host, self.port)

    def publish(self, spec: ChannelSpec, data: bytes, time_ns: int) -> None:
        channel = self._channels.get(spec.topic)
        if channel is None:
            schema = self._foxglove.Schema(
                name=spec.schema_name, encoding=spec.schema_encoding, data=spec.schema_data
            )
            channel = self._foxglove.Channel(
                spec.topic,
                schema=schema,
                message_encoding=spec.message_encoding,
                context=self._context,
            )
            self._channels[spec.topic] = channel
        channel.log(data, log_time=max(time_ns, 0))

    def close(self) -> None:
        for channel in self._channels.values():
            channel.close()
        self.server.stop()
