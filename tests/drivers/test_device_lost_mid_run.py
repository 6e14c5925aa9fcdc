"""A device lost mid-run: every stop is tried, the run FAILS naming it, with its real ticks."""

from __future__ import annotations

import io
import logging
import threading
import time
from pathlib import Path

import py_trees
import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.emulators.registry import lookup
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator
from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.runner import EXIT_FAILURE, RunOptions, run_tree
from bookbot_bt.skills.spec import SkillSpec
from bookbot_bt.skills.support.steps import Steps, StepSkill
from tests.skills.stubs import StubArm, StubGripper

EMULATOR_CONFIG = Path(__file__).resolve().parents[2] / "docs" / "robot-emulator.yaml"


class Lost(StubArm):
    """An arm whose port went away: every poll and every stop raises."""

    def __init__(self) -> None:
        super().__init__()
        self.stops = 0

    def status(self) -> object:  # type: ignore[override]
        raise DriverError("port /dev/ttyUSB0 lost: [Errno 5] Input/output error", device="arm")

    def stop(self) -> None:
        self.stops += 1
        raise DriverError("the bus /dev/ttyUSB0 is closed", device="arm")


class TwoGoals(StepSkill):
    """Starts the gripper, then the arm, and waits on the arm."""

    spec = SkillSpec(name="two_goals", description="open the gripper, then move the arm")

    def __init__(self, arm: StubArm, gripper: StubGripper) -> None:
        super().__init__("two goals")
        self.arm, self.gripper = arm, gripper

    def steps(self) -> Steps:
        self.gripper.open_to(0.05)
        self._active.append(self.gripper)
        yield from self.await_goal(self.arm, lambda: self.arm.move_to([0.1] * 6), "reach")


def test_every_device_is_stopped_and_the_reason_names_the_lost_one(
    caplog: pytest.LogCaptureFixture,
) -> None:
    clock = SimClock()
    arm, gripper = Lost(), StubGripper()
    skill = TwoGoals(arm, gripper)
    skill.setup(clock=clock)
    with caplog.at_level(logging.ERROR, logger="bookbot.skills"):
        skill.tick_once()
    assert skill.status == py_trees.common.Status.FAILURE
    assert (
        arm.stops == 1 and gripper.script.stopped == 1
    )  # the gripper was stopped after the arm failed
    assert "arm failed to stop" in skill.feedback_message
    assert "port /dev/ttyUSB0 lost" in skill.feedback_message
    assert any("arm failed to stop" in record.getMessage() for record in caplog.records)


def vanish_when_moving(stop: threading.Event) -> None:
    """Pull the servo bus's cable as soon as the arm is given a goal away from rest."""
    while not stop.is_set():
        try:
            emulator = lookup("dynamixel")
        except KeyError:
            time.sleep(0.01)
            continue
        assert isinstance(emulator, ServoBusEmulator)
        if any(emulator.servos[i].get(ct.GOAL_POSITION) != 2048 for i in range(1, 7)):
            emulator.vanish()
            return
        time.sleep(0.005)


def test_a_bus_lost_mid_move_ends_the_run_failure_naming_the_arm(tmp_path: Path) -> None:
    tree = tmp_path / "reach.yaml"
    tree.write_text("tree: reach\nroot: {go_home: {pose: carry}}\n")
    stop = threading.Event()
    watcher = threading.Thread(target=vanish_when_moving, args=(stop,), daemon=True)
    watcher.start()
    try:
        options = RunOptions(
            config_path=EMULATOR_CONFIG, display="quiet", stream=io.StringIO(), timeout_s=20
        )
        result = run_tree(str(tree), {}, options)
    finally:
        stop.set()
        watcher.join(timeout=2)
    assert result.exit_code == EXIT_FAILURE, result.reason
    assert result.outcome == "FAILURE"
    assert result.ticks >= 1
    assert "arm" in result.reason and "lost" in result.reason
