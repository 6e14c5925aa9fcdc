"""The runner's safe stop: drivers are stepped each tick, then stopped and closed."""

from __future__ import annotations

import io
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pytest

from bookbot_bt.clock import SimClock
from bookbot_bt.drivers.interfaces import (
    DONE,
    Arm,
    Camera,
    DriverSet,
    Frame,
    GoalStatus,
    Gripper,
    JointTrajectory,
    LaserProjector,
    MobileBase,
    Pose2D,
)
from bookbot_bt.runner import EXIT_SUCCESS, EXIT_TIMEOUT, RunOptions, run_tree


class Journal:
    def __init__(self) -> None:
        self.events: list[str] = []
        self.steps: list[float] = []

    def step_to(self, now_s: float) -> None:
        self.steps.append(now_s)


class Base(MobileBase):
    def __init__(self, journal: Journal) -> None:
        self.journal = journal

    def follow_path(
        self, waypoints: Sequence[Pose2D], *, speed_mps: float = 0.3, tolerance_m: float = 0.01
    ) -> None:
        self.journal.events.append("base.follow_path")

    def odometry(self) -> Pose2D:
        return Pose2D(0.0, 0.0, 0.0)

    def velocity(self) -> tuple[float, float]:
        return (0.0, 0.0)

    def status(self) -> GoalStatus:
        return DONE

    def stop(self) -> None:
        self.journal.events.append("base.stop")

    def close(self) -> None:
        self.journal.events.append("base.close")


class Nothing(Arm, Gripper, Camera, LaserProjector):  # one stand-in for the other four
    joint_names = ("j1",)

    def __init__(self, journal: Journal, name: str) -> None:
        self.journal = journal
        self.name = name

    def move_to(self, positions: Sequence[float], *, duration_s: float | None = None) -> None:
        return None

    def follow(self, trajectory: JointTrajectory) -> None:
        return None

    def joint_positions(self) -> Any:
        return [0.0]

    def joint_velocities(self) -> Any:
        return [0.0]

    def open_to(self, width_m: float) -> None:
        return None

    def grasp(self, *, force_n: float = 10.0) -> None:
        return None

    def width(self) -> float:
        return 0.0

    def holding(self) -> bool:
        return False

    def capture(self) -> Frame:
        raise NotImplementedError

    def set(self, on: bool) -> None:
        return None

    def is_on(self) -> bool:
        return False

    def status(self) -> GoalStatus:
        return DONE

    def stop(self) -> None:
        self.journal.events.append(f"{self.name}.stop")

    def close(self) -> None:
        self.journal.events.append(f"{self.name}.close")


def driver_set(journal: Journal) -> DriverSet:
    arm, gripper, camera, laser = (
        Nothing(journal, n) for n in ("arm", "gripper", "camera", "laser")
    )
    return DriverSet(Base(journal), arm, gripper, camera, laser, simulated=True, world=journal)


def tree(tmp_path: Path, body: str) -> str:
    path = tmp_path / "t.yaml"
    path.write_text(textwrap.dedent(body).lstrip("\n"))
    return str(path)


def test_drivers_are_stepped_each_tick_then_stopped_and_closed(tmp_path: Path) -> None:
    journal = Journal()
    seen: list[Mapping[str, Any]] = []
    options = RunOptions(
        drivers=driver_set(journal),
        clock=SimClock(),
        display="quiet",
        stream=io.StringIO(),
        rate_hz=10,
        on_finish=lambda drivers, blackboard: seen.append(blackboard),
    )
    result = run_tree(tree(tmp_path, "tree: t\nroot: {wait: {seconds: 0.3}}\n"), options=options)
    assert result.exit_code == EXIT_SUCCESS
    assert journal.steps == pytest.approx([0.0, 0.1, 0.2, 0.3])
    devices = ("base", "arm", "gripper", "camera", "laser")
    assert journal.events == [f"{d}.stop" for d in devices] + [f"{d}.close" for d in devices]
    assert len(seen) == 1


def test_timeout_halts_then_closes_the_drivers(tmp_path: Path) -> None:
    journal = Journal()
    options = RunOptions(
        drivers=driver_set(journal),
        clock=SimClock(),
        display="quiet",
        stream=io.StringIO(),
        timeout_s=0.5,
    )
    body = "tree: t\nroot:\n  sequence: [{running: {name: Forever}}]\n"
    result = run_tree(tree(tmp_path, body), options=options)
    assert result.exit_code == EXIT_TIMEOUT
    assert journal.events[-1] == "laser.close" and "base.stop" in journal.events
