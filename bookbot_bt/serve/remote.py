"""`ProcessLink`: the robot worker in a process of its own, behind the same `RobotLink`.

The robot's work (the simulated world, perception, planning) then never holds the web
server's interpreter: the service's latency does not depend on what the robot computes,
and a crash of the robot's process is reported, not shared. Commands go to the child over
a pipe; the child's events (the frozen dataclasses of `link`) come back over a queue and
are handed to the subscribers by a reader thread, which also keeps the newest state and
view for `state()` and `latest_view()`. The child ignores SIGINT (the parent stops it in
order) and halts and exits when the parent's end of the pipe closes (the parent died).
This is the shape a network link takes: only `link`'s data crosses.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import queue
import threading
from dataclasses import replace
from typing import Any

from bookbot_bt.config import RobotConfig
from bookbot_bt.errors import BookbotError
from bookbot_bt.serve.link import (
    Job,
    JobUpdate,
    LinkEvent,
    RobotState,
    ShelfView,
)
from bookbot_bt.serve.mirror import LinkMirror
from bookbot_bt.serve.worker import WorkerOptions

LOGGER = logging.getLogger("bookbot.serve")

#: How long the child may take to open the robot's devices (s).
START_TIMEOUT_S = 120.0


class ProcessLink(LinkMirror):
    """A `RobotWorker` run in a child process (implements `RobotLink`)."""

    def __init__(self, config: RobotConfig, options: WorkerOptions | None = None) -> None:
        super().__init__(config)
        self.options = options or WorkerOptions()
        context = multiprocessing.get_context("spawn")
        self._commands, child_end = context.Pipe()
        self._events: Any = context.Queue()
        self._process = context.Process(
            target=_child,
            args=(child_end, self._events, config, self.options),
            name="bookbot-robot",
            daemon=True,
        )
        self._child_end = child_end
        self._halted = False
        self._closed = threading.Event()
        self._reader = threading.Thread(target=self._read, name="bookbot-link", daemon=True)

    def start(self) -> None:
        """Start the child and wait until its devices are open.

        Raises:
            BookbotError: the child could not open the robot (its message), or took too long.
        """
        self._process.start()
        self._child_end.close()
        try:
            first = self._events.get(timeout=START_TIMEOUT_S)
        except queue.Empty:
            self._process.kill()
            raise BookbotError(f"the robot did not start within {START_TIMEOUT_S:g} s") from None
        if isinstance(first, tuple) and first and first[0] == "error":
            self._process.join(10)
            raise BookbotError(str(first[1]))
        self._take(first)
        self._reader.start()

    # --- RobotLink ----------------------------------------------------------------------
    def submit(self, job: Job) -> bool:
        with self._lock:
            if self._state.mode != "idle" or self._halted or self._closed.is_set():
                return False
            self._state = replace(self._state, mode="busy", request_id=job.request_id)
        return self._send("submit", job)

    def cancel(self, request_id: int) -> bool:
        with self._lock:
            if self._state.request_id != request_id:
                return False
        return self._send("cancel", request_id)

    def halt(self, reason: str) -> None:
        with self._lock:
            self._halted = True
        self._send("halt", reason)

    def resume(self) -> None:
        with self._lock:
            self._halted = False
        self._send("resume", None)

    def close(self) -> None:
        if self._process.is_alive():
            self._send("close", None)
            self._process.join(30)
            if self._process.is_alive():
                LOGGER.error("the robot's process did not stop: killing it")
                self._process.kill()
                self._process.join(10)
        self._closed.set()
        with contextlib.suppress(Exception):
            self._commands.close()
        if self._reader.is_alive():
            self._reader.join(5)

    # --- the parent's side ------------------------------------------------------------
    def _send(self, command: str, value: Any) -> bool:
        try:
            with self._lock:
                self._commands.send((command, value))
        except (OSError, ValueError, BrokenPipeError):
            LOGGER.error("the robot's process is gone: %s not sent", command)
            return False
        return True

    def _read(self) -> None:
        while not self._closed.is_set():
            try:
                event = self._events.get(timeout=0.5)
            except queue.Empty:
                if not self._process.is_alive():
                    self._gone()
                    return
                continue
            except (EOFError, OSError):
                self._gone()
                return
            self._take(event)

    def _gone(self) -> None:
        if self._closed.is_set():
            return
        LOGGER.error("the robot's process ended (exit code %s)", self._process.exitcode)
        reason = f"the robot's process ended (exit code {self._process.exitcode})"
        with self._lock:
            self._halted = True
            request_id = self._state.request_id
        if request_id is not None:
            self._take(JobUpdate(request_id, "failed", reason))
        self._take(replace(self.state(), mode="halted", request_id=None, reason=reason))

    def _take(self, event: LinkEvent) -> None:
        with self._lock:
            if isinstance(event, RobotState):
                self._state = event
            elif isinstance(event, ShelfView):
                self._view = event
            listeners = list(self._listeners)
        for listener in listeners:
            try:
                listener(event)
            except Exception:
                LOGGER.exception("a listener failed")


# --- the child's side --------------------------------------------------------------------
def _child(commands: Any, events: Any, config: RobotConfig, options: WorkerOptions) -> None:
    import signal

    from bookbot_bt.serve.worker import RobotWorker

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops the robot in order
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    worker = RobotWorker(config, options)
    try:
        worker.start()
    except BaseException as error:
        events.put(("error", f"{type(error).__name__}: {error}" if not str(error) else str(error)))
        return
    events.put(worker.state())
    worker.subscribe(events.put)
    try:
        while True:
            try:
                command, value = commands.recv()
            except (EOFError, OSError):  # the parent is gone: stop the robot safely
                break
            if command == "close":
                break
            if command == "submit" and not worker.submit(value):
                events.put(JobUpdate(value.request_id, "failed", "the robot refused the job"))
            elif command == "cancel":
                worker.cancel(value)
            elif command == "halt":
                worker.halt(value)
            elif command == "resume":
                worker.resume()
    finally:
        worker.close()
        events.close()
        events.join_thread()
