"""`RobotWorker`: one robot (simulated by default) run by its own thread, behind `RobotLink`.

The worker owns the robot's devices, its clock and the executive: for each job it builds
``fetch_book`` with the job's target, ticks it at a fixed rate (simulated time as fast as
it goes with ``fast``, else paced to the wall clock), and after a delivery hands the book
over at the desk (``hand_over.yaml``: open the fingers, arm to its rest pose). Commands
(submit, cancel, halt, resume) are taken between ticks, so a halt stops the tree within
one tick. Events go to the subscribers from the worker's thread.
"""

from __future__ import annotations

import contextlib
import logging
import queue
import threading
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, cast

from bookbot_bt import api
from bookbot_bt.clock import Clock, SimClock, WallClock
from bookbot_bt.config import RobotConfig
from bookbot_bt.serve.execution import FAILURE, SUCCESS, TreeRun
from bookbot_bt.serve.link import (
    Job,
    JobPhase,
    JobUpdate,
    LinkEvent,
)
from bookbot_bt.serve.mirror import LinkMirror
from bookbot_bt.serve.views import FrameTap, make_view

LOGGER = logging.getLogger("bookbot.serve")

#: The chore after a delivery: the reader takes the book, the arm goes to its rest pose.
HAND_OVER_TREE = Path(__file__).with_name("hand_over.yaml")


@dataclass(frozen=True)
class WorkerOptions:
    """How the worker runs its robot.

    Attributes:
        fast: simulated time as fast as the machine goes (else paced to the wall clock).
        rate_hz: ticks per second of the robot's clock.
        job_timeout_s: a job taking longer (robot's clock) fails.
        tree: the tree a job runs (its parameters: shelf, board, by, position_m, y_m).
    """

    fast: bool = False
    rate_hz: float = 20.0
    job_timeout_s: float = 600.0
    tree: str = "fetch_book"


@dataclass
class _Active:
    job: Job | None  # None: the hand-over chore
    run: TreeRun
    started_clock_s: float
    started_wall_s: float
    views_seen: Any = None


class RobotWorker(LinkMirror):
    """The robot behind the service (implements `RobotLink`)."""

    def __init__(self, config: RobotConfig, options: WorkerOptions | None = None) -> None:
        super().__init__(config)
        self.options = options or WorkerOptions()
        self._commands: queue.Queue[tuple[str, Any]] = queue.Queue()
        self._active: _Active | None = None
        self._halted = ""
        self._closed = threading.Event()
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self.clock: Clock = SimClock() if config.simulated else WallClock()
        self._thread = threading.Thread(target=self._main, name="bookbot-robot", daemon=True)

    # --- RobotLink ----------------------------------------------------------------------
    def start(self) -> None:
        """Open the devices (in the worker's thread) and wait until they are ready.

        Raises:
            BookbotError: the config's devices could not be opened.
        """
        self._thread.start()
        self._ready.wait()
        if self._error is not None:
            raise self._error

    def submit(self, job: Job) -> bool:
        with self._lock:
            if self._state.mode != "idle" or self._halted or self._closed.is_set():
                return False
            self._state = replace(self._state, mode="busy", request_id=job.request_id)
        self._commands.put(("submit", job))
        return True

    def cancel(self, request_id: int) -> bool:
        with self._lock:
            if self._state.request_id != request_id:
                return False
        self._commands.put(("cancel", request_id))
        return True

    def halt(self, reason: str) -> None:
        with self._lock:
            self._halted = reason or "halted by the operator"
        self._commands.put(("halt", self._halted))

    def resume(self) -> None:
        self._commands.put(("resume", None))

    def close(self) -> None:
        if self._thread.is_alive():
            self._commands.put(("close", None))
            self._thread.join(timeout=30.0)
        self._closed.set()

    # --- the worker's thread --------------------------------------------------------
    def _main(self) -> None:
        try:
            self._open()
        except BaseException as error:
            self._error = error
            self._ready.set()
            return
        self._ready.set()
        try:
            self._loop()
        except Exception:
            LOGGER.exception("the robot worker failed")
            with contextlib.suppress(Exception):
                self._stop_active("the robot worker failed")
        finally:
            self._closed.set()
            for problem in self.drivers.close_all():
                LOGGER.warning("while closing the devices: %s", problem)

    def _open(self) -> None:
        from bookbot_bt.drivers.factory import build_drivers
        from bookbot_bt.kinematics import Robot
        from bookbot_bt.perception import SensorModel

        self.robot = Robot.load(self.config.robot_description_path)
        self.sensor = SensorModel.from_yaml(self.config.sensor_path)
        drivers = build_drivers(self.config, self.clock)
        self.tap = FrameTap(drivers.camera)
        self.drivers = replace(drivers, camera=cast(Any, self.tap))
        # The tree a job will run, every node not yet ticked (loading it touches nothing).
        idle = api.load(self.options.tree)
        nodes = TreeRun.describe(idle)
        self._publish_state(mode="idle", tree=idle.name, nodes=nodes)

    def _loop(self) -> None:
        period_s = 1.0 / self.options.rate_hz
        while True:
            active = self._active
            try:
                command = self._commands.get(block=active is None)
            except queue.Empty:
                command = None
            if command is not None:
                if self._obey(*command):
                    return
                continue
            if active is None:
                continue
            deadline = time.monotonic() + period_s
            self._step(active)
            if isinstance(self.clock, SimClock):
                self.clock.advance(period_s)
            if not self.options.fast or not isinstance(self.clock, SimClock):
                _sleep_until(deadline)
            else:
                time.sleep(0)  # let the web server's threads have the interpreter a moment

    def _obey(self, command: str, value: Any) -> bool:
        """Carry out one command; True when the worker must end."""
        if command == "submit":
            self._start(value)
        elif command == "cancel":
            active = self._active
            if active is not None and active.job is not None and active.job.request_id == value:
                self._stop_active("cancelled by the reader", phase="cancelled")
        elif command == "halt":
            self._stop_active(value)
            self._publish_state(mode="halted", request_id=None, reason=value)
        elif command == "resume":
            with self._lock:
                self._halted = ""
            if self._active is None:
                self._publish_state(mode="idle", request_id=None, reason="")
        elif command == "close":
            self._stop_active("the server stopped")
            return True
        return False

    def _start(self, job: Job) -> None:
        target = job.target
        params = {
            "shelf": target.shelf,
            "board": target.board,
            "by": "position",
            "position_m": target.position_m,  # fetch_book stands in front of it
        }
        try:
            run = self._build(self.options.tree, params)
        except Exception as error:
            self._emit(JobUpdate(job.request_id, "failed", f"cannot start: {error}"))
            self._publish_state(mode="halted" if self._halted else "idle", request_id=None)
            return
        self._active = _Active(job, run, self.clock.now(), time.monotonic())
        self._emit(JobUpdate(job.request_id, "running", clock_s=self.clock.now()))
        nodes = run.nodes()
        self._publish_state(
            mode="busy", request_id=job.request_id, tree=run.name, nodes=nodes, ticks=0
        )

    def _build(self, tree: str | Path, params: dict[str, Any]) -> TreeRun:
        return TreeRun(
            tree,
            params,
            drivers=self.drivers,
            clock=self.clock,
            robot=self.robot,
            config=self.config,
            rate_hz=self.options.rate_hz,
        )

    def _step(self, active: _Active) -> None:
        status = active.run.tick()
        self._watch_views(active)
        elapsed_s = self.clock.now() - active.started_clock_s
        if status == SUCCESS:
            self._finish(active, "delivered", "")
        elif status == FAILURE:
            self._finish(active, "failed", active.run.failure_reason())
        elif elapsed_s > self.options.job_timeout_s:
            active.run.halt()
            self._finish(active, "failed", f"timed out after {elapsed_s:.0f} s")
        else:
            self._publish_state(nodes=active.run.nodes(), ticks=active.run.ticks)

    def _finish(self, active: _Active, phase: JobPhase, reason: str) -> None:
        active.run.close()
        self._active = None
        nodes = active.run.nodes()
        if active.job is not None:
            self._emit(self._update(active, phase, reason))
            if phase == "delivered":
                self._hand_over()
                return
        elif phase != "delivered":
            reason = f"the hand-over failed: {reason}"
            with self._lock:
                self._halted = reason
            self._publish_state(mode="halted", request_id=None, nodes=nodes, reason=reason)
            return
        mode = "halted" if self._halted else "idle"
        self._publish_state(mode=mode, request_id=None, nodes=nodes, ticks=active.run.ticks)

    def _update(self, active: _Active, phase: JobPhase, reason: str) -> JobUpdate:
        assert active.job is not None
        attempts = active.run.blackboard("/fetch/attempts", 0)
        return JobUpdate(
            request_id=active.job.request_id,
            phase=phase,
            reason=reason,
            attempts=int(attempts or 0),
            clock_s=self.clock.now(),
            duration_clock_s=self.clock.now() - active.started_clock_s,
            duration_wall_s=time.monotonic() - active.started_wall_s,
        )

    def _hand_over(self) -> None:
        run = self._build(HAND_OVER_TREE, {})
        self._active = _Active(None, run, self.clock.now(), time.monotonic())
        self._publish_state(mode="busy", request_id=None, tree=run.name, nodes=run.nodes(), ticks=0)

    def _stop_active(self, reason: str, phase: JobPhase = "failed") -> None:
        active = self._active
        if active is None:
            return
        active.run.halt(gently=phase == "cancelled")
        self._active = None
        if active.job is not None:
            self._emit(self._update(active, phase, reason))
        mode = "halted" if self._halted else "idle"
        nodes, ticks = active.run.nodes(), active.run.ticks
        self._publish_state(mode=mode, request_id=None, nodes=nodes, ticks=ticks)

    def _watch_views(self, active: _Active) -> None:
        views = active.run.blackboard("/shelf/views")
        if not views or views is active.views_seen:
            return
        active.views_seen = views
        shelf = str(active.run.blackboard("/shelf/id", ""))
        board = int(active.run.blackboard("/shelf/board", 0) or 0)
        books = active.run.blackboard("/shelf/books", ()) or ()
        with self._lock:
            next_id = 1 if self._view is None else self._view.id + 1
        try:
            view = make_view(next_id, shelf, board, views, books, self.tap, self.sensor)
        except Exception:
            LOGGER.exception("the shelf view could not be drawn")
            return
        if view is not None:
            with self._lock:
                self._view = view
            self._emit(view)

    def _publish_state(self, **changes: Any) -> None:
        pose = self.drivers.base.odometry()
        with self._lock:
            state = self._state
            updated = replace(state, **changes, pose=(pose.x, pose.y, pose.yaw))
            updated = replace(updated, clock_s=self.clock.now())
            if replace(updated, clock_s=state.clock_s, version=state.version) == state:
                return
            self._state = replace(updated, version=state.version + 1)
            state = self._state
        self._emit(state)

    def _emit(self, event: LinkEvent) -> None:
        with self._lock:
            listeners = list(self._listeners)
        for listener in listeners:
            try:
                listener(event)
            except Exception:
                LOGGER.exception("a listener failed")


def _sleep_until(deadline: float) -> None:
    delay = deadline - time.monotonic()
    if delay > 0:
        time.sleep(delay)
