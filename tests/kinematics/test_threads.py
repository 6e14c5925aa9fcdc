"""Kinematics called from several threads at once (the tick and the planners' workers)."""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator

import numpy as np
import pytest

from bookbot_bt.kinematics.robot import Robot


@pytest.fixture
def fast_switching() -> Iterator[None]:
    """Let threads switch every few bytecodes, so a shared buffer is caught at once."""
    before = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        yield
    finally:
        sys.setswitchinterval(before)


def _configuration(robot: Robot, k: int) -> np.ndarray:
    arm = np.array([0.3 * k - 0.6, -0.4, 0.9, 0.1 * k, 0.5, -0.2 * k])
    return np.asarray(robot.configuration(base=(0.1 * k, -0.2, 0.05 * k), arm=arm))


def test_fk_from_two_threads_gives_each_its_own_answer(fast_switching: None) -> None:
    robot = Robot.load()
    configurations = [_configuration(robot, k) for k in range(2)]
    expected = [robot.fk(q, "hand").homogeneous.copy() for q in configurations]
    wrong: list[int] = []
    start = threading.Barrier(2)

    def work(k: int) -> None:
        start.wait(5.0)
        for _ in range(2000):
            got = robot.fk(configurations[k], "hand").homogeneous
            if not np.allclose(got, expected[k], atol=1e-12):
                wrong.append(k)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30.0)
    assert not wrong, f"{len(wrong)} of 4000 poses came from the other thread's configuration"


def test_each_thread_has_its_own_data() -> None:
    robot = Robot.load()
    mine = robot.data
    theirs: list[object] = []
    thread = threading.Thread(target=lambda: theirs.append(robot.data))
    thread.start()
    thread.join(5.0)
    assert robot.data is mine
    assert theirs and theirs[0] is not mine
