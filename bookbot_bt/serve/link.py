"""The one interface between the web service and a robot worker.

Requests go in (`Job`, cancel, halt, resume); states, tree snapshots and shelf views come
out (`RobotState`, `JobUpdate`, `ShelfView`), all plain frozen data with a JSON form, so
that the same interface can later run over a network link. The service never sees a
driver, a tree node or the blackboard: only what is here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

RobotMode = Literal["idle", "busy", "halted"]
JobPhase = Literal["running", "delivered", "failed", "cancelled"]


@dataclass(frozen=True)
class Target:
    """The book to fetch, as a catalogue or a click on a view gives it.

    Attributes:
        shelf, board: where the book stands (board 0 = the lowest).
        position_m: approximate shelf-frame y of the spine's middle (+ = left).
    """

    shelf: str
    board: int
    position_m: float


@dataclass(frozen=True)
class Job:
    """One request for the robot: fetch ``target`` and bring it to the desk."""

    request_id: int
    target: Target


@dataclass(frozen=True)
class NodeState:
    """One node of the running tree: its id (path of child indices), name, kind, status."""

    id: str
    parent: str | None
    name: str
    kind: str
    status: str  # py_trees' status name: INVALID, RUNNING, SUCCESS or FAILURE
    feedback: str = ""

    def as_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "parent": self.parent,
            "name": self.name,
            "kind": self.kind,
            "status": self.status,
            "feedback": self.feedback,
        }


@dataclass(frozen=True)
class RobotState:
    """What the robot is doing now.

    Attributes:
        mode: idle (ready for a job), busy (running one) or halted (by the operator).
        pose: the base's pose on the map (x_m, y_m, theta_rad), as its odometry has it.
        request_id: the job running, if any.
        tree: the name of the tree running ('' when none).
        nodes: every node of that tree, depth first, with its status (the last run's
            statuses stay until the next one starts).
        ticks: ticks of that tree so far.
        clock_s: the robot's clock.
        reason: why it is halted ('' otherwise).
        version: rises whenever anything above changes.
    """

    mode: RobotMode
    pose: tuple[float, float, float]
    request_id: int | None = None
    tree: str = ""
    nodes: tuple[NodeState, ...] = ()
    ticks: int = 0
    clock_s: float = 0.0
    reason: str = ""
    version: int = 0

    def as_json(self) -> dict[str, Any]:
        x, y, theta = self.pose
        return {
            "state": self.mode,
            "pose": {"x_m": round(x, 4), "y_m": round(y, 4), "theta_rad": round(theta, 4)},
            "request_id": self.request_id,
            "tree": self.tree,
            "nodes": [node.as_json() for node in self.nodes],
            "ticks": self.ticks,
            "clock_s": round(self.clock_s, 3),
            "reason": self.reason,
            "version": self.version,
        }


@dataclass(frozen=True)
class JobUpdate:
    """A job started or ended.

    Attributes:
        request_id: the job's request.
        phase: running, or how it ended.
        reason: why it failed or was cancelled ('' otherwise).
        attempts: fetch attempts made so far.
        clock_s: the robot's clock when this happened.
        duration_clock_s, duration_wall_s: from the job's start to its end (0 while running).
    """

    request_id: int
    phase: JobPhase
    reason: str = ""
    attempts: int = 0
    clock_s: float = 0.0
    duration_clock_s: float = 0.0
    duration_wall_s: float = 0.0


@dataclass(frozen=True)
class ViewBook:
    """A book detected in a shelf view.

    Attributes:
        column_left, column_right: image columns of its spine edges (px, left < right).
        position_m: shelf-frame y of the spine's middle.
        thickness_m: its measured thickness.
        partial: the image border cuts it (its place is uncertain).
    """

    column_left: float
    column_right: float
    position_m: float
    thickness_m: float
    partial: bool


@dataclass(frozen=True)
class ShelfView:
    """The robot's picture of a board, with the books it found outlined.

    Attributes:
        id: rises with every new view.
        shelf, board: what it shows.
        png: the rectified image with every detected book outlined and numbered (PNG).
        width_px, height_px: its size.
        books: the books, left to right in the image.
        clock_s: when it was taken (the robot's clock).
    """

    id: int
    shelf: str
    board: int
    png: bytes = field(repr=False)
    width_px: int
    height_px: int
    books: tuple[ViewBook, ...]
    clock_s: float


LinkEvent = RobotState | JobUpdate | ShelfView
Listener = Callable[[LinkEvent], None]


class RobotLink(Protocol):
    """What the service asks of one robot (a `RobotWorker` in this process)."""

    def submit(self, job: Job) -> bool:
        """Start ``job``; False when the robot is busy or halted (nothing happens then)."""
        ...

    def cancel(self, request_id: int) -> bool:
        """Stop the job of ``request_id`` if it runs (every terminate() runs); False if not."""
        ...

    def halt(self, reason: str) -> None:
        """Stop the robot within one tick and refuse jobs until `resume`."""
        ...

    def resume(self) -> None:
        """Accept jobs again after a halt."""
        ...

    def state(self) -> RobotState:
        """The robot's state now."""
        ...

    def latest_view(self) -> ShelfView | None:
        """The newest shelf view, or None before the first scan."""
        ...

    def subscribe(self, listener: Listener) -> None:
        """Call ``listener`` (from the worker's thread) with every event from now on."""
        ...

    def close(self) -> None:
        """Halt, stop and close the robot's devices, and end the worker."""
        ...
