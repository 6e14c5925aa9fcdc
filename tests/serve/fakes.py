"""A stand-in robot behind the `RobotLink` interface, finished by hand, for API tests.

The real worker (tests/serve/test_worker.py) runs the simulated robot; this one lets a
test hold a job running as long as it needs, so that queueing and refusals are exact.
"""

from __future__ import annotations

import threading

from bookbot_bt.serve.link import (
    Job,
    JobPhase,
    JobUpdate,
    LinkEvent,
    Listener,
    NodeState,
    RobotState,
    ShelfView,
    ViewBook,
)

NODES = (
    NodeState("0", None, "Fetch book", "sequence", "INVALID"),
    NodeState("0.0", "0", "Drive to shelf", "navigate", "INVALID"),
)


class FakeRobot:
    """Takes one job at a time and keeps it running until `finish` is called."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.listeners: list[Listener] = []
        self.jobs: list[Job] = []
        self.cancelled: list[int] = []
        self.current: Job | None = None
        self.mode = "idle"
        self.reason = ""
        self.view: ShelfView | None = None
        self.version = 0
        self.closed = False

    def _emit(self, event: LinkEvent) -> None:
        for listener in list(self.listeners):
            listener(event)

    def _publish(self) -> None:
        self.version += 1
        self._emit(self.state())

    def submit(self, job: Job) -> bool:
        with self.lock:
            if self.mode != "idle":
                return False
            self.current, self.mode = job, "busy"
            self.jobs.append(job)
        self._emit(JobUpdate(job.request_id, "running"))
        self._publish()
        return True

    def finish(self, phase: JobPhase = "delivered", reason: str = "") -> None:
        job = self.current
        assert job is not None, "no job is running"
        with self.lock:
            self.current = None
            self.mode = "halted" if self.reason else "idle"
        self._emit(JobUpdate(job.request_id, phase, reason, attempts=1, duration_clock_s=30.0))
        self._publish()

    def cancel(self, request_id: int) -> bool:
        if self.current is None or self.current.request_id != request_id:
            return False
        self.cancelled.append(request_id)
        self.finish("cancelled", "cancelled by the reader")
        return True

    def halt(self, reason: str) -> None:
        self.reason = reason
        if self.current is not None:
            self.finish("failed", f"halted: {reason}")
        self.mode = "halted"
        self._publish()

    def resume(self) -> None:
        self.reason = ""
        self.mode = "idle" if self.current is None else "busy"
        self._publish()

    def state(self) -> RobotState:
        return RobotState(
            mode=self.mode,  # type: ignore[arg-type]
            pose=(1.0, 2.0, 0.5),
            request_id=self.current.request_id if self.current else None,
            tree="fetch_book",
            nodes=NODES,
            reason=self.reason,
            version=self.version,
        )

    def latest_view(self) -> ShelfView | None:
        return self.view

    def show(self, view: ShelfView) -> None:
        self.view = view
        self._emit(view)

    def subscribe(self, listener: Listener) -> None:
        self.listeners.append(listener)

    def close(self) -> None:
        self.closed = True


def shelf_view(view_id: int = 1, shelf: str = "B1", board: int = 1) -> ShelfView:
    """A 100 px wide view of two books: columns 10-30 (y +0.10 m) and 50-80 (y 0.0 m)."""
    books = (
        ViewBook(10.0, 30.0, 0.10, 0.02, False),
        ViewBook(50.0, 80.0, 0.0, 0.03, False),
    )
    return ShelfView(view_id, shelf, board, b"\x89PNG fake", 100, 60, books, 12.5)
