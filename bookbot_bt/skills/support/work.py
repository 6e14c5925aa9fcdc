"""Long work off the tick: perception and planning in a worker thread behind a skill.

A tick must only poll (ARCHITECTURE.md): perception of a frame pair and planning an
extraction take up to ~150 ms, which at 20 Hz would stall every other node, a stop
included. `offload` hands such a computation to a small thread pool and yields (RUNNING)
until its result arrives; when the skill is halted, the job is cancelled (a job not yet
started never starts; a running one is told to stop through its `Cancelled` flag when it
checks it, and its result is dropped).

Frames too: `await_frame` asks the camera for a frame (`Camera.request`) and yields
until it is delivered; a halted skill cancels the request.

Time. A tick never waits: it polls. On a wall clock a job's result is taken on the first
tick after it is done. Under the simulated clock (the runner steps it as fast as the
machine allows, deterministic for a seed) the world must not depend on how fast this
machine computes, so a job holds the skill for a fixed, declared clock time (``charge_s``:
what the work is charged on the simulated clock) and is held on the clock's ledger
(`bookbot_bt.lockstep`) until then: if the worker is not done when the charge runs out,
the executive waits for it *between* ticks, before the next tick, with the clock stopped
(the simulated world does not move while the computer thinks). So the result is taken on
the first tick at or after the charge, whatever this machine's speed. A sim frame is
held the same way, due at its exposure instant. Skills run on scripted stand-ins (no
simulated config) are charged nothing. Every job's measured wall time and its charge go
on the blackboard (``/work/last``, ``/work/total_s``, ``/work/charged_s``) so that a
benchmark can charge the larger of the two.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Generator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, TypeVar

from bookbot_bt import lockstep
from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.interfaces import Camera, Frame, FrameRequest

T = TypeVar("T")

#: Threads shared by every skill of the process (perception and planning release the GIL
#: in OpenCV, numpy and Pinocchio; two threads keep one slow job from queueing another).
WORKERS = 2

#: Clock time planning an extraction or a return is charged under the simulation (s).
PLAN_CHARGE_S = 0.15

#: Blackboard keys of the work report.
LAST_KEY = "/work/last"
TOTAL_KEY = "/work/total_s"
CHARGED_KEY = "/work/charged_s"

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def pool() -> ThreadPoolExecutor:
    """The process's worker pool, its threads started when it is made (at a skill's setup:
    starting a thread takes milliseconds, which the first job would add to its tick)."""
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=WORKERS, thread_name_prefix="bookbot-work")
            started = threading.Barrier(WORKERS + 1)
            for _ in range(WORKERS):  # each waits for the others: one thread per worker
                _pool.submit(started.wait, 10.0)
            started.wait(10.0)
        return _pool


class Cancelled:
    """A flag a long job may check between its stages to stop early."""

    def __init__(self) -> None:
        self._event = threading.Event()

    def set(self) -> None:
        self._event.set()

    def __bool__(self) -> bool:
        return self._event.is_set()


@dataclass(frozen=True)
class WorkReport:
    """What one offloaded job cost.

    Attributes:
        what: the job's name ("perception", "planning", ...).
        wall_s: measured wall time of the computation in the worker.
        charged_s: clock time the skill was held for it (0 on a wall clock: there the
            clock itself charges it).
        started_s: clock time the job was submitted.
    """

    what: str
    wall_s: float
    charged_s: float
    started_s: float


class Job:
    """One computation in the worker pool, with its cancel flag and measured cost."""

    def __init__(self, what: str, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
        self.what = what
        self.cancelled = Cancelled()
        self.wall_s = 0.0

        def timed() -> Any:
            start = time.perf_counter()
            try:
                return fn(*args)
            finally:
                self.wall_s = time.perf_counter() - start

        self.future: Future[Any] = pool().submit(timed)

    def cancel(self) -> None:
        self.cancelled.set()
        self.future.cancel()

    def done(self) -> bool:
        return self.future.done()


def offload(
    skill: Any, what: str, charge_s: float, fn: Callable[..., T], *args: Any
) -> Generator[None, None, T]:
    """Run ``fn(*args)`` in the worker pool; yield until its result arrives; return it.

    ``skill`` is the `StepSkill` that waits (its clock, blackboard and job list are used:
    a halted skill cancels its jobs). Exceptions of ``fn`` are raised here, in the tick.
    """
    job = Job(what, fn, args)
    jobs: list[Any] = skill.__dict__.setdefault("_jobs", [])
    jobs.append(job)
    clock = skill.clock
    started_s = float(clock.now())
    simulated = isinstance(clock, SimClock)
    if not getattr(skill.config, "simulated", False):
        charge_s = 0.0  # a scripted test rig: no world to keep in step
    due_s = started_s + charge_s
    if simulated:
        lockstep.hold(clock, due_s, job.future)
    try:
        while not job.done() or (simulated and clock.now() < due_s - lockstep.EPSILON_S):
            yield  # a poll: the lockstep wait, if any, is the executive's, between ticks
        result: T = job.future.result()
    finally:
        if job in jobs:
            jobs.remove(job)
        if not job.done():
            job.cancel()
            lockstep.release(clock, job.future)
    charged = float(clock.now()) - started_s if simulated else 0.0
    report = WorkReport(what, job.wall_s, charged, started_s)
    skill.write(LAST_KEY, report)
    skill.write(TOTAL_KEY, float(skill.read(TOTAL_KEY, 0.0) or 0.0) + job.wall_s)
    skill.write(CHARGED_KEY, float(skill.read(CHARGED_KEY, 0.0) or 0.0) + charged)
    return result


def await_frame(skill: Any, camera: Camera) -> Generator[None, None, Frame]:
    """Ask ``camera`` for a frame exposed from now on; yield until it comes; return it.

    Under the simulated clock the request is held on the clock until its due time (the
    exposure), so the frame is taken on the next tick whatever the render's wall time.
    A halted skill (or a closed generator) cancels the request. A camera's error is
    raised here, in the tick (a `DriverError`: the skill fails with it).
    """
    request: FrameRequest = camera.request()
    pending: list[Any] = skill.__dict__.setdefault("_jobs", [])
    pending.append(request)
    lockstep.hold(skill.clock, request.due_s, request.future)
    try:
        while not request.done():
            yield
        return request.result()
    finally:
        if request in pending:
            pending.remove(request)
        if not request.done():
            request.cancel()
            lockstep.release(skill.clock, request.future)


def cancel_jobs(skill: Any) -> None:
    """Cancel every job and frame request a halted skill still waits for."""
    for job in skill.__dict__.pop("_jobs", []):
        job.cancel()
        lockstep.release(getattr(skill, "clock", None), job.future)
