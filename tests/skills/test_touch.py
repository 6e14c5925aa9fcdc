"""Feeling a finger press on a book through the loads of the joints the plan holds still."""

from __future__ import annotations

import numpy as np

from bookbot_bt.drivers.interfaces import JointTrajectory
from bookbot_bt.skills.support.touch import TouchWatch

NAMES = ("j1", "j2", "j3", "j4", "j5", "j6")


def swing(duration_s: float = 2.0) -> JointTrajectory:
    """Joint 6 swings by 1.5 rad; the others stay."""
    times = np.array([0.0, duration_s])
    positions = np.zeros((2, 6))
    positions[1, 5] = 1.5
    return JointTrajectory(NAMES, times, positions)


STEADY = np.array([0.0, 0.2, -0.1, 0.0, 0.0, 0.9])


def watch_of(rng: np.random.Generator) -> TouchWatch:
    """A watch whose free loads are the mean of 6 noisy readings at rest."""
    free = np.mean([STEADY + 0.03 * rng.standard_normal(6) for _ in range(6)], axis=0)
    return TouchWatch(swing(), free)


def run(
    watch: TouchWatch, rng: np.random.Generator, press: float, from_s: float
) -> tuple[int, float, float] | None:
    """Readings at 20 Hz with noise 0.03; joint 2 feels ``press`` from ``from_s``."""
    speeds = np.zeros(6)
    for k in range(40):
        t = 0.05 * k
        loads = 0.03 * rng.standard_normal(6) + STEADY
        if t >= from_s:
            loads[1] += press
        felt = watch.update(t, loads, speeds)
        if felt is not None:
            return felt[0], felt[1], t
    return None


def test_a_press_on_a_still_joint_is_felt_soon() -> None:
    rng = np.random.default_rng(1)
    felt = run(watch_of(rng), rng, press=0.12, from_s=1.0)
    assert felt is not None
    joint, departure, t = felt
    assert NAMES[joint] == "j2" and departure > 0.06
    assert 1.0 <= t <= 1.35


def test_noise_and_a_steady_load_are_not_a_press() -> None:
    """Gravity's steady load and the moving joint's large load raise nothing, in many
    swings of noise alone."""
    rng = np.random.default_rng(2)
    alarms = sum(run(watch_of(rng), rng, press=0.0, from_s=0.0) is not None for _ in range(300))
    assert alarms <= 1


def test_a_joint_the_plan_moves_is_not_watched() -> None:
    """Joint 6 moves: a load on it is the motion's own."""
    watch = TouchWatch(swing(), np.zeros(6))
    for k in range(40):
        loads = np.zeros(6)
        loads[5] = 0.5 if k > 20 else 0.0
        assert watch.update(0.05 * k, loads, np.zeros(6)) is None


def press_from_rest(watch: TouchWatch, press: float) -> float | None:
    """Joint 2 feels ``press`` from the tick its joints come to rest (t 0), noise-free:
    the trajectory time at which the watch feels it."""
    for k in range(40):
        loads = STEADY.copy()
        loads[1] += press
        if watch.update(0.05 * k, loads, np.zeros(6)) is not None:
            return 0.05 * k
    return None


def test_a_strong_press_is_felt_before_the_whole_window_is_in() -> None:
    """A press that starts as the joints come to rest: the full window of 10 readings
    (half a second after the settle) is too late (the finger drags the book back all the
    while); with ``least`` the last few readings' mean, against the threshold scaled up,
    feels it within four readings."""
    full = press_from_rest(TouchWatch(swing(), STEADY, threshold=0.07, window=10), 0.2)
    early = press_from_rest(TouchWatch(swing(), STEADY, threshold=0.07, window=10, least=4), 0.2)
    assert full is not None and early is not None
    assert full >= 0.15 + 0.05 * 9 - 1e-9
    assert early <= 0.15 + 0.05 * 3 + 1e-9
    # a weak press (just over the threshold) needs nearly the whole window, as before
    weak = press_from_rest(TouchWatch(swing(), STEADY, threshold=0.07, window=10, least=4), 0.08)
    assert weak is not None and weak >= 0.15 + 0.05 * 6 - 1e-9


def test_noise_is_no_press_with_the_shorter_windows() -> None:
    """The shorter windows' scaled thresholds keep the noise's false alarms as rare."""
    rng = np.random.default_rng(3)
    free = np.mean([STEADY + 0.03 * rng.standard_normal(6) for _ in range(6)], axis=0)
    alarms = sum(
        run(TouchWatch(swing(), free, window=10, least=4), rng, press=0.0, from_s=0.0) is not None
        for _ in range(300)
    )
    assert alarms <= 2
