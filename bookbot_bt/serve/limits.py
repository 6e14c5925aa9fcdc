"""Refusing request bodies over 16 KiB (413), whether announced or streamed.

A pure ASGI middleware: a ``Content-Length`` over the limit is answered at once; a body
sent without one (chunked) is counted as it arrives and cut off with the same answer. It
also adds the security headers every answer carries.
"""

from __future__ import annotations

import json
from typing import Any

#: The largest request body accepted (bytes).
MAX_BODY_BYTES = 16 * 1024

SECURITY_HEADERS = (
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
    (
        b"content-security-policy",
        b"default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self';"
        b" connect-src 'self'; frame-ancestors 'none'",
    ),
)

Scope = dict[str, Any]
Receive = Any
Send = Any


class BodyLimit:
    """ASGI middleware around ``app`` with a body limit of ``max_bytes``."""

    def __init__(self, app: Any, max_bytes: int = MAX_BODY_BYTES) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope.get("headers", []):
            if name == b"content-length":
                try:
                    length = int(value)
                except ValueError:
                    await self._refuse(send, 400, "bad Content-Length")
                    return
                if length > self.max_bytes:
                    await self._refuse(send, 413, self._message())
                    return
        received = 0
        too_large = False
        replaced = False

        async def counted() -> Any:
            # A streamed body over the limit is cut short: the app sees its end, and its
            # answer is replaced by the refusal below.
            nonlocal received, too_large
            if too_large:
                return {"type": "http.disconnect"}
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.max_bytes:
                    too_large = True
                    return {"type": "http.request", "body": b"", "more_body": False}
            return message

        async def send_checked(message: dict[str, Any]) -> None:
            nonlocal replaced
            if replaced:
                return
            if too_large and message["type"] == "http.response.start":
                replaced = True
                await self._refuse(send, 413, self._message())
                return
            if message["type"] == "http.response.start":
                headers = [*message.get("headers", []), *SECURITY_HEADERS]
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, counted, send_checked)

    def _message(self) -> str:
        return f"request body over {self.max_bytes // 1024} KiB"

    @staticmethod
    async def _refuse(send: Send, status: int, message: str) -> None:
        body = json.dumps({"detail": message}).encode()
        headers = [
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
            *SECURITY_HEADERS,
        ]
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": body})
