"""The builtin skills, ticked by hand with every status asserted."""

from __future__ import annotations

import logging

import py_trees
import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.skills.builtin.check import Check
from bookbot_bt.skills.builtin.failure import Failure
from bookbot_bt.skills.builtin.log import Log
from bookbot_bt.skills.builtin.running import Running
from bookbot_bt.skills.builtin.set import Set
from bookbot_bt.skills.builtin.success import Success
from bookbot_bt.skills.builtin.wait import Wait

S = py_trees.common.Status


def status_of(behaviour: py_trees.behaviour.Behaviour) -> py_trees.common.Status:
    """The status, read through a call (so that type narrowing does not stick)."""
    return behaviour.status


@pytest.fixture(autouse=True)
def clean_blackboard() -> None:
    py_trees.blackboard.Blackboard.clear()


def test_success_failure_running() -> None:
    for skill, expected in ((Success("s"), S.SUCCESS), (Running("r"), S.RUNNING)):
        skill.tick_once()
        assert skill.status == expected
    failure = Failure("f", {"reason": "no gap"})
    failure.tick_once()
    assert failure.status == S.FAILURE and failure.feedback_message == "no gap"


def test_wait_counts_clock_time_not_ticks() -> None:
    clock = SimClock()
    wait = Wait("w", {"seconds": 1.0})
    wait.setup(clock=clock)
    statuses = []
    for _ in range(4):
        wait.tick_once()
        statuses.append(wait.status)
        clock.advance(0.4)
    assert statuses == [S.RUNNING, S.RUNNING, S.RUNNING, S.SUCCESS]


def test_wait_preempted_logs_its_terminate(caplog: pytest.LogCaptureFixture) -> None:
    wait = Wait("Pause", {"seconds": 5.0})
    wait.setup(clock=SimClock())
    wait.tick_once()
    assert wait.status == S.RUNNING
    with caplog.at_level(logging.INFO, logger="bookbot.tree"):
        wait.stop(S.INVALID)
    assert status_of(wait) == S.INVALID
    assert "Pause: preempted, terminate() ran" in caplog.text


def test_set_then_check() -> None:
    root = py_trees.composites.Sequence(
        "seq",
        memory=True,
        children=[
            Set("set", {"key": "/target/index", "value": 2}),
            Check("yes", {"key": "/target/index", "equals": 2}),
        ],
    )
    root.tick_once()
    assert [c.status for c in root.children] == [S.SUCCESS, S.SUCCESS]
    assert py_trees.blackboard.Blackboard.storage["/target/index"] == 2
    differs = Check("no", {"key": "target/index", "equals": 3})
    differs.tick_once()
    assert differs.status == S.FAILURE and "= 2, not == 3" in differs.feedback_message
    missing = Check("missing", {"key": "/nothing", "equals": 1})
    missing.tick_once()
    assert missing.status == S.FAILURE and missing.feedback_message == "/nothing is not set"


def test_log_writes_the_message(caplog: pytest.LogCaptureFixture) -> None:
    log = Log("log", {"message": "hello", "level": "warning"})
    with caplog.at_level(logging.INFO, logger="bookbot.tree"):
        log.tick_once()
    assert log.status == S.SUCCESS
    assert [(r.levelname, r.message) for r in caplog.records] == [("WARNING", "hello")]
