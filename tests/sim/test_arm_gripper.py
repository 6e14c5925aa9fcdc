"""The simulated arm and gripper: limits, tracking, wavering, opening and closing over time."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.errors import LimitError
from bookbot_bt.drivers.interfaces import JointTrajectory
from bookbot_bt.drivers.sim import SimWorld
from tests.sim.conftest import WorldFactory, run


def _inward(world: SimWorld, step: np.ndarray) -> np.ndarray:
    """The arm's joints moved by ``|step|`` toward the middle of their limits."""
    q = np.array(world.arm.joint_positions())
    middle = 0.5 * (world.arm.lower + world.arm.upper)
    out: np.ndarray = q + np.abs(step) * np.sign(middle - q + 1e-9)
    return out


def test_move_to_reaches_the_goal_within_the_velocity_limits(make_world: WorldFactory) -> None:
    world = make_world()
    arm = world.arm
    goal = _inward(world, np.array([0.5, 0.3, 0.4, 0.2, 0.6, 0.3]))
    arm.move_to(goal.tolist())
    fastest = np.zeros(6)
    while arm.status().running and world.now_s < 10.0:
        run(world, 0.05)
        fastest = np.maximum(fastest, np.abs(arm.joint_velocities()))
    assert arm.status().done
    assert np.allclose(arm.joint_positions(), goal, atol=1e-3)
    assert np.all(fastest <= arm.speed_limits * (1 + 1e-9))
    assert not arm.joint_positions().flags.writeable


def test_a_goal_outside_the_limits_names_the_joint(make_world: WorldFactory) -> None:
    world = make_world()
    goal = np.array(world.arm.joint_positions())
    goal[1] = 5.0
    with pytest.raises(LimitError) as caught:
        world.arm.move_to(goal.tolist())
    assert caught.value.joint == "j2"


def test_a_trajectory_faster_than_the_limits_is_refused(make_world: WorldFactory) -> None:
    world = make_world()
    q = np.array(world.arm.joint_positions())
    fast = JointTrajectory(world.arm.joint_names, np.array([0.0, 0.1]), np.array([q, q + 1.0]))
    with pytest.raises(LimitError):
        world.arm.follow(fast)


def test_a_trajectory_is_followed_in_time(make_world: WorldFactory) -> None:
    world = make_world()
    q = np.array(world.arm.joint_positions())
    step = _inward(world, np.full(6, 0.1)) - q
    rows = np.array([q, q + step, q + 2 * step])
    world.arm.follow(JointTrajectory(world.arm.joint_names, np.array([0.0, 1.0, 2.0]), rows))
    run(world, 1.0)
    assert np.allclose(world.arm.joint_positions(), q + step, atol=0.02)
    run(world, 2.0, world.arm)
    assert world.arm.status().done
    assert np.allclose(world.arm.joint_positions(), q + 2 * step, atol=1e-3)


def test_stop_holds_the_arm(make_world: WorldFactory) -> None:
    world = make_world()
    world.arm.move_to(_inward(world, np.full(6, 0.5)).tolist())
    run(world, 0.3)
    world.arm.stop()
    held = np.array(world.arm.joint_positions())
    run(world, 1.0)
    assert np.array_equal(world.arm.joint_positions(), held)


def test_the_hand_wavers_by_millimetres_while_the_joints_stand_still(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=2, waver_mm=2.0)
    cameras = []
    for _ in range(100):
        run(world, 0.1)
        cameras.append(world.hand()["camera"][:3, 3].copy())
    spread = np.ptp(np.array(cameras), axis=0)
    assert np.all(spread > 0.0005) and np.all(spread < 0.0045)
    steady = make_world(seed=2, waver_mm=0.0)
    run(steady, 1.0)
    first = steady.hand()["camera"][:3, 3].copy()
    run(steady, 1.0)
    assert np.array_equal(first, steady.hand()["camera"][:3, 3])


def test_gripper_opens_over_time_and_closes_on_nothing(make_world: WorldFactory) -> None:
    world = make_world()
    gripper = world.gripper
    gripper.open_to(0.04)
    run(world, 0.4)
    assert gripper.status().running
    assert 0.0 < gripper.width() < 0.04
    run(world, 2.0, gripper)
    assert gripper.status().done and gripper.width() == pytest.approx(0.04)
    gripper.grasp()
    run(world, 2.0, gripper)
    assert gripper.status().done
    assert gripper.width() == 0.0 and not gripper.holding()
    with pytest.raises(LimitError):
        gripper.open_to(0.2)
