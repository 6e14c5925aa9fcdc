"""Long work off the tick: a skill offloads a computation, polls it, and cancels it."""

from __future__ import annotations

import threading
import time
from types import SimpleNamespace
from typing import Any

import py_trees
import pytest

from bookbot_bt.clock import SimClock, WallClock
from bookbot_bt.skills.spec import SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES, ArmSkill
from bookbot_bt.skills.support.steps import Steps
from bookbot_bt.skills.support.work import Cancelled, WorkReport, offload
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


def test_on_the_simulator_the_work_is_charged_its_declared_clock_time() -> None:
    clock = SimClock()
    skill = node(lambda: 42, clock, simulated=True)
    statuses = []
    for _ in range(20):
        skill.tick_once()
        statuses.append(skill.status)
        if skill.status != Status.RUNNING:
            break
        clock.advance(0.05)
    # 0.2 s at 20 Hz: four ticks RUNNING, then the result.
    assert statuses == [Status.RUNNING] * 4 + [Status.SUCCESS]
    assert blackboard("/test/result") == 42
    report = blackboard("/work/last")
    assert isinstance(report, WorkReport) and report.what == "planning"
    assert report.charged_s == pytest.approx(0.2)
    assert blackboard("/work/charged_s") >= 0.2 - 1e-9


def test_on_the_simulator_a_slow_job_holds_the_world_until_it_is_done() -> None:
    clock = SimClock()

    def slow() -> str:
        time.sleep(0.3)
        return "late"

    skill = node(slow, clock, simulated=True)
    for _ in range(4):
        skill.tick_once()
        clock.advance(0.05)
    skill.tick_once()  # the charge is spent: this tick waits for the worker
    assert skill.status == Status.SUCCESS
    assert blackboard("/test/result") == "late"
    assert blackboard("/work/last").wall_s >= 0.29


def test_on_a_wall_clock_ticks_only_poll_while_the_worker_computes() -> None:
    gate = threading.Event()
    skill = node(lambda: gate.wait(5.0) and "done", WallClock(), simulated=False)
    longest = 0.0
    for _ in range(5):
        start = time.perf_counter()
        skill.tick_once()
        longest = max(longest, time.perf_counter() - start)
        assert skill.status == Status.RUNNING
    gate.set()
    for _ in range(200):
        skill.tick_once()
        if skill.status != Status.RUNNING:
            break
        time.sleep(0.005)
    assert skill.status == Status.SUCCESS and blackboard("/test/result") == "done"
    assert longest < 0.05  # a poll, not the job (which waited on the gate)


def test_halting_the_skill_cancels_its_job() -> None:
    started, gate = threading.Event(), threading.Event()
    flags: list[Cancelled] = []
    ran_after_halt = []

    def job() -> str:
        started.set()
        gate.wait(5.0)
        ran_after_halt.append(bool(flags and flags[0]))
        return "ignored"

    skill = node(job, WallClock(), simulated=False)
    skill.tick_once()
    assert started.wait(5.0)
    flags.extend(j.cancelled for j in skill.__dict__["_jobs"])
    skill.stop(Status.INVALID)
    assert flags and bool(flags[0])  # the running job was told to stop
    gate.set()
    for _ in range(100):
        if ran_after_halt:
            break
        time.sleep(0.01)
    assert ran_after_halt == [True]
    assert blackboard("/test/result") is None  # its result was dropped
