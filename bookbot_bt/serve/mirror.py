"""`LinkMirror`: what a robot link keeps for the server between the robot's events.

Both links (`RobotWorker` in a thread, `ProcessLink` in a child process) answer the
server's reads from here: the newest state and shelf view, the subscribers, and the
simulated library's catalogue. Only the link's own thread writes, under the lock.
"""

from __future__ import annotations

import threading

from bookbot_bt.config import RobotConfig
from bookbot_bt.library.catalogue import CatalogueEntry
from bookbot_bt.serve.link import Listener, RobotState, ShelfView


class LinkMirror:
    """The newest state and view of one robot, and who listens to it."""

    def __init__(self, config: RobotConfig) -> None:
        self.config = config
        self._lock = threading.Lock()
        self._listeners: list[Listener] = []
        self._state = RobotState(mode="idle", pose=(0.0, 0.0, 0.0))
        self._view: ShelfView | None = None

    def state(self) -> RobotState:
        with self._lock:
            return self._state

    def latest_view(self) -> ShelfView | None:
        with self._lock:
            return self._view

    def subscribe(self, listener: Listener) -> None:
        with self._lock:
            self._listeners.append(listener)

    def catalogue(self) -> list[CatalogueEntry]:
        """The simulated library's catalogue (empty for a real one: import a CSV)."""
        if not self.config.simulated:
            return []
        from bookbot_bt.serve.simcatalogue import sim_catalogue

        return sim_catalogue(self.config)
