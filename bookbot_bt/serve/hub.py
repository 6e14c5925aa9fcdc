"""Fan-out of live events to the page's Server-Sent Events streams.

Events are published from any thread (the robot's, the dispatcher's, a handler's) and
delivered into each subscriber's asyncio queue on the server's event loop. Robot states
come many times a second while the robot moves: a subscriber is told "the robot changed"
once until it has sent the newest state, so a slow reader gets the latest state, not a
backlog. A subscriber whose queue overflows is dropped (its browser reconnects).
"""

from __future__ import annotations

import asyncio
import threading
from dataclasses import dataclass, field
from typing import Any

#: Events a subscriber may have waiting before it is dropped.
MAX_PENDING = 500


@dataclass(eq=False)
class Subscriber:
    """One open event stream: the reader it belongs to and its queue of events."""

    reader: str | None
    loop: asyncio.AbstractEventLoop
    queue: asyncio.Queue[tuple[str, Any]] = field(default_factory=asyncio.Queue)
    robot_pending: bool = False
    dropped: bool = False


class Hub:
    """Publishes ``(kind, payload)`` events to every subscriber."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._subscribers: set[Subscriber] = set()
        self.robot: dict[str, Any] | None = None  # the newest robot state (JSON)

    def subscribe(self, reader: str | None) -> Subscriber:
        """A new subscriber on the running event loop."""
        subscriber = Subscriber(reader, asyncio.get_running_loop())
        with self._lock:
            self._subscribers.add(subscriber)
        return subscriber

    def unsubscribe(self, subscriber: Subscriber) -> None:
        with self._lock:
            self._subscribers.discard(subscriber)

    @property
    def count(self) -> int:
        with self._lock:
            return len(self._subscribers)

    def publish(self, kind: str, payload: Any) -> None:
        """Send an event to every subscriber (thread-safe; never blocks)."""
        if kind == "robot":
            with self._lock:
                self.robot = payload
        with self._lock:
            subscribers = list(self._subscribers)
        for subscriber in subscribers:
            try:
                subscriber.loop.call_soon_threadsafe(self._deliver, subscriber, kind, payload)
            except RuntimeError:  # its loop is closed
                self.unsubscribe(subscriber)

    def _deliver(self, subscriber: Subscriber, kind: str, payload: Any) -> None:
        if subscriber.dropped:
            return
        if kind == "robot":
            if subscriber.robot_pending:
                return
            subscriber.robot_pending = True
            payload = None  # the stream sends the newest state when it gets there
        if subscriber.queue.qsize() >= MAX_PENDING:
            subscriber.dropped = True
            subscriber.queue.put_nowait(("drop", None))
            return
        subscriber.queue.put_nowait((kind, payload))

    def newest_robot(self, subscriber: Subscriber) -> dict[str, Any] | None:
        """The robot state to send now (and the subscriber may be told again)."""
        subscriber.robot_pending = False
        with self._lock:
            return self.robot
