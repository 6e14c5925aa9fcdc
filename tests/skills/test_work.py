"""Long work off the tick: a skill offloads a computation or asks for a frame, polls it,
and cancels it; under the simulated clock the lockstep wait is between ticks, not in one.

The slow work here waits on a gate the test opens: while it is closed a tick that returns
at all has not waited for the work (no wall-clock thresholds).
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import Future
from types import SimpleNamespace
from typing import Any

import py_trees
import pytest

from bookbot_bt import lockstep
from bookbot_bt.clock import SimClock, WallClock
from bookbot_bt.drivers.interfaces import Camera, Frame, FrameRequest
from bookbot_bt.skills.spec import SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES, ArmSkill
from bookbot_bt.skills.support.steps import Steps
from bookbot_bt.skills.support.work import Cancelled, WorkReport, await_frame, offload
from tests.skills.rig import blackboard

Status = py_trees.common.Status


class Think(ArmSkill):
    """Offloads ``job`` and writes its result to ``/test/result``."""

    spec = SkillSpec(
        name="think_for_test",
        description="a test skill that offloads work",
        writes={"/test/result": "the job's result", **WORK_WRITES},
    )
    job: Any = None
    charge_s = 0.2

    def steps(self) -> Steps:
        result = yield from offload(self, "planning", self.charge_s, self.job)
        self.write("/test/result", result)


def node(job: Any, clock: Any, simulated: bool) -> Think:
    skill = Think("think", {})
    skill.job = job
    skill.setup(clock=clock, config=SimpleNamespace(simulated=simulated))
    return skill


def gated(gate: threading.Event, value: Any = "done") -> Any:
    def job() -> Any:
        if not gate.wait(10.0):
            raise AssertionError("the test never opened the gate")
        return value

    return job


def test_on_the_simulator_the_work_is_charged_its_declared_clock_time() -> None:
    clock = SimClock()
    skill = node(lambda: 42, clock, simulated=True)
    statuses = []
    for _ in range(20):
        lockstep.settle(clock)  # as the executive does between ticks
        skill.tick_once()
        statuses.append(skill.status)
        if skill.status != Status.RUNNING:
            break
        clock.advance(0.05)
    # 0.2 s at 20 Hz: four ticks RUNNING, then the result, however fast the worker was.
    assert statuses == [Status.RUNNING] * 4 + [Status.SUCCESS]
    assert blackboard("/test/result") == 42
    report = blackboard("/work/last")
    assert isinstance(report, WorkReport) and report.what == "planning"
    assert report.charged_s == pytest.approx(0.2)
    assert blackboard("/work/charged_s") == pytest.approx(0.2)


def test_on_the_simulator_a_slow_job_keeps_the_tick_polling_and_the_world_waits() -> None:
    clock, gate = SimClock(), threading.Event()
    skill = node(gated(gate, "late"), clock, simulated=True)
    for _ in range(4):
        skill.tick_once()
        clock.advance(0.05)
    book = lockstep.ledger(clock)
    assert book is not None and book.pending() == 1
    for _ in range(3):  # the charge is spent, the job is not done: the ticks only poll
        skill.tick_once()
        assert skill.status == Status.RUNNING
    assert clock.now() == pytest.approx(0.2)  # nobody moved the world meanwhile
    threading.Timer(0.05, gate.set).start()
    waited_s = lockstep.settle(clock)  # between ticks: waits for the worker, clock stopped
    assert waited_s > 0.0 and book.pending() == 0 and clock.now() == pytest.approx(0.2)
    skill.tick_once()
    assert skill.status == Status.SUCCESS and blackboard("/test/result") == "late"
    assert blackboard("/work/last").charged_s == pytest.approx(0.2)  # as declared: repeatable
    assert blackboard("/work/last").wall_s >= 0.04  # the measured cost is kept beside it


def test_on_a_wall_clock_ticks_only_poll_while_the_worker_computes() -> None:
    gate = threading.Event()
    clock = WallClock()
    skill = node(gated(gate), clock, simulated=False)
    for _ in range(5):
        skill.tick_once()
        assert skill.status == Status.RUNNING  # returned with the gate shut: no wait
    assert lockstep.ledger(clock) is None  # nothing is held on a wall clock
    gate.set()
    for _ in range(500):
        skill.tick_once()
        if skill.status != Status.RUNNING:
            break
        time.sleep(0.005)
    assert skill.status == Status.SUCCESS and blackboard("/test/result") == "done"


def test_halting_the_skill_cancels_its_job() -> None:
    started, gate = threading.Event(), threading.Event()
    flags: list[Cancelled] = []
    ran_after_halt = []

    def job() -> str:
        started.set()
        gate.wait(5.0)
        ran_after_halt.append(bool(flags and flags[0]))
        return "ignored"

    clock = SimClock()
    skill = node(job, clock, simulated=True)
    skill.tick_once()
    assert started.wait(5.0)
    flags.extend(j.cancelled for j in skill.__dict__["_jobs"])
    skill.stop(Status.INVALID)
    assert flags and bool(flags[0])  # the running job was told to stop
    clock.advance(1.0)
    book = lockstep.ledger(clock)
    assert book is not None and book.pending() == 0  # the world no longer waits for it
    assert lockstep.settle(clock) == 0.0
    gate.set()
    for _ in range(100):
        if ran_after_halt:
            break
        time.sleep(0.01)
    assert ran_after_halt == [True]
    assert blackboard("/test/result") is None  # its result was dropped


# -- frames ----------------------------------------------------------------------------


class SlowCamera(Camera):
    """A camera whose frames come when the test delivers them."""

    def __init__(self, clock: SimClock) -> None:
        self.clock = clock
        self.requests: list[FrameRequest] = []

    def request(self) -> FrameRequest:
        request = FrameRequest(Future(), due_s=self.clock.now())
        self.requests.append(request)
        return request

    def capture(self) -> Frame:
        raise AssertionError("a skill must request frames, not capture them")

    def deliver(self, stamp_s: float) -> None:
        import numpy as np

        future = self.requests[-1].future
        if future.set_running_or_notify_cancel():
            future.set_result(Frame(np.zeros((4, 4), np.uint8), stamp_s))


class Look(ArmSkill):
    spec = SkillSpec(
        name="look_for_test",
        description="a test skill that takes one frame",
        writes={"/test/frame": "the frame"},
    )

    def steps(self) -> Steps:
        frame = yield from await_frame(self, self.drivers.camera)
        self.write("/test/frame", frame)


def looking(clock: SimClock, camera: Camera) -> Look:
    skill = Look("look", {})
    skill.setup(clock=clock, drivers=SimpleNamespace(camera=camera))
    return skill


def test_a_skill_polls_for_its_frame_and_takes_it_when_it_comes() -> None:
    clock = SimClock()
    camera = SlowCamera(clock)
    skill = looking(clock, camera)
    for _ in range(3):
        skill.tick_once()
        assert skill.status == Status.RUNNING  # the frame is not there: no wait
    assert len(camera.requests) == 1  # asked once, polled since
    camera.deliver(stamp_s=0.0)
    skill.tick_once()
    assert skill.status == Status.SUCCESS
    assert blackboard("/test/frame").stamp_s == 0.0


def test_the_world_waits_between_ticks_for_a_frame_due_and_halting_cancels_it() -> None:
    clock = SimClock()
    camera = SlowCamera(clock)
    skill = looking(clock, camera)
    skill.tick_once()
    book = lockstep.ledger(clock)
    assert book is not None and book.pending() == 1  # due at its exposure: held
    threading.Timer(0.05, camera.deliver, kwargs={"stamp_s": 0.0}).start()
    assert lockstep.settle(clock) > 0.0 and book.pending() == 0
    skill.tick_once()
    assert skill.status == Status.SUCCESS

    again = looking(clock, camera)
    again.tick_once()
    request = camera.requests[-1]
    again.stop(Status.INVALID)
    assert request.cancelled() and book.pending() == 0
    camera.deliver(stamp_s=1.0)  # too late: dropped
    assert request.cancelled()


def test_a_tapped_request_hands_its_frame_on_once_when_taken() -> None:
    import numpy as np

    seen: list[Frame] = []
    frame = Frame(np.zeros((2, 2), np.uint8), 1.5)
    request = FrameRequest.ready(frame)
    request.on_result(seen.append)
    assert request.result() is frame and request.result() is frame
    assert seen == [frame]
