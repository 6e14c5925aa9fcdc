"""``GET /api/events``: the live channel, as Server-Sent Events.

Each event is ``event: KIND`` with one JSON ``data:`` line. On connecting a client gets
the robot's state, every request of the queue and the latest view; then:

- ``request``: a request changed (its state, its place in the queue), as
  ``GET /api/requests/{id}`` shows it to this reader;
- ``robot``: the robot's state with every node of the tree, as ``GET /api/robot`` gives
  it (at most one pending per client: a slow client gets the newest, not a backlog);
- ``view``: a new shelf view, as ``GET /api/views/latest`` gives it;
- a comment line every 15 s keeps proxies from closing the stream.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator
from typing import Any

from bookbot_bt.serve.hub import Subscriber
from bookbot_bt.serve.render import request_json
from bookbot_bt.serve.service import Service

KEEPALIVE_S = 15.0

#: Least time between two robot states sent to one client (s).
ROBOT_INTERVAL_S = 0.05


def frame(kind: str, data: Any) -> str:
    return f"event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"


async def stream(service: Service, reader: str | None) -> AsyncIterator[str]:
    """The event stream of one client (``reader`` None: not signed in)."""
    subscriber = service.hub.subscribe(reader)
    try:
        yield "retry: 1000\n\n"
        yield frame("robot", service.robot_json())
        positions = service.store.queue_positions()
        for request in service.store.requests(limit=50):
            yield frame("request", request_json(request, reader, positions=positions))
        view = service.latest_view()
        if view is not None:
            yield frame("view", service.view_json(view))
        async for text in _events(service, subscriber):
            yield text
    finally:
        service.hub.unsubscribe(subscriber)


async def _events(service: Service, subscriber: Subscriber) -> AsyncIterator[str]:
    while True:
        try:
            kind, payload = await asyncio.wait_for(subscriber.queue.get(), KEEPALIVE_S)
        except asyncio.TimeoutError:
            yield ": keep-alive\n\n"
            continue
        if kind == "drop":
            return
        if kind == "robot":
            state = service.hub.newest_robot(subscriber)
            if state is not None:
                yield frame("robot", state)
            await asyncio.sleep(ROBOT_INTERVAL_S)
        elif kind == "request":
            request, positions = payload
            yield frame("request", request_json(request, subscriber.reader, positions=positions))
        else:
            yield frame(kind, payload)
