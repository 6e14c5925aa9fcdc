"""FK/IK round trips, Jacobians against finite differences, limits, failure reasons."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from bookbot_bt.kinematics import NoIKSolution, Robot


def random_q(robot: Robot, rng: np.random.Generator) -> np.ndarray:
    q = rng.uniform(robot.lower_limits, robot.upper_limits)
    q[list(robot.base_indices)] = rng.uniform(-2.0, 2.0, 3)
    return q


def errors(robot: Robot, q: np.ndarray, frame: str, target: pin.SE3) -> tuple[float, float]:
    err = pin.log6(robot.fk(q, frame).actInv(target))
    return float(np.linalg.norm(err.linear)), float(np.linalg.norm(err.angular))


@pytest.mark.parametrize(
    ("frame", "base_fixed"), [("hand", False), ("gripper", True)], ids=["hand+base", "gripper-arm"]
)
def test_round_trip_1000_reachable_poses(robot: Robot, frame: str, base_fixed: bool) -> None:
    rng = np.random.default_rng(2026)
    fixed = (*robot.base_joint_names, *robot.finger_joint_names) if base_fixed else ()
    worst_m = worst_rad = 0.0
    for _ in range(1000):
        q_true = random_q(robot, rng)
        target = robot.fk(q_true, frame)
        q0 = robot.home(base=q_true[list(robot.base_indices)])
        q0 = robot.with_joints(q0, finger_left=q_true[9], finger_right=q_true[10])
        q = robot.ik(target, frame, q0=q0, fixed=fixed)
        assert robot.within_limits(q)
        assert not q.flags.writeable
        for name in fixed:
            assert q[robot.index(name)] == q0[robot.index(name)]
        err_m, err_rad = errors(robot, q, frame, target)
        worst_m, worst_rad = max(worst_m, err_m), max(worst_rad, err_rad)
    assert worst_m < 1e-4
    assert np.degrees(worst_rad) < 0.05


def test_jacobian_matches_finite_differences(robot: Robot) -> None:
    rng = np.random.default_rng(7)
    eps = 1e-6
    for frame in ("hand", "camera", "gripper", "finger_left_tip"):
        for _ in range(10):
            q = random_q(robot, rng)
            J = robot.jacobian(q, frame)
            T0 = robot.fk(q, frame)
            numeric = np.zeros_like(J)
            for i in range(robot.model.nq):
                dq = np.zeros(robot.model.nq)
                dq[i] = eps
                T1 = robot.fk(q + dq, frame)
                numeric[:3, i] = (T1.translation - T0.translation) / eps
                numeric[3:, i] = pin.log3(T1.rotation @ T0.rotation.T) / eps
            assert np.max(np.abs(J - numeric)) < 1e-5


def test_fixed_joints_hold(robot: Robot) -> None:
    rng = np.random.default_rng(3)
    q_true = random_q(robot, rng)
    q_true[robot.index("j6")] = 0.4
    target = robot.fk(q_true, "hand")
    q0 = robot.with_joints(robot.home(base=q_true[:3]), j6=0.4)
    q = robot.ik(target, "hand", q0=q0, fixed=("base_x", "base_y", "base_yaw", "j6"))
    assert q[robot.index("j6")] == 0.4
    assert q[:3] == pytest.approx(q_true[:3], abs=0)


def test_out_of_reach(robot: Robot) -> None:
    q0 = robot.home()
    far = pin.SE3(np.eye(3), np.array([2.5, 0.0, 0.8]))
    with pytest.raises(NoIKSolution) as info:
        robot.ik(far, "hand", q0=q0, fixed=robot.base_joint_names)
    assert info.value.reason == "out_of_reach"
    assert "from the shoulder" in str(info.value)
    high = pin.SE3(np.eye(3), np.array([0.5, 0.0, 2.5]))
    with pytest.raises(NoIKSolution) as info:
        robot.ik(high, "hand", q0=q0)
    assert info.value.reason == "out_of_reach"


def test_joint_limit_is_named(robot: Robot) -> None:
    # Everything but j5 held: the target needs j5 beyond its upper limit.
    q0 = robot.home()
    j5 = robot.index("j5")
    beyond = robot.upper_limits[j5] + 0.3
    target = robot.fk(robot.with_joints(q0, j5=beyond), "gripper")
    held = [n for n in robot.joint_names if n != "j5"]
    with pytest.raises(NoIKSolution) as info:
        robot.ik(target, "gripper", q0=q0, fixed=held, restarts=2)
    assert info.value.reason == "joint_limit"
    assert info.value.joint == "j5"
    assert info.value.q_best is not None
    assert info.value.q_best[j5] == pytest.approx(robot.upper_limits[j5])
    assert info.value.best_error > 0


def test_a_whole_turn_is_taken_back_into_the_limits(robot: Robot) -> None:
    # j6 spans more than a turn: a target past its upper limit is reached a turn lower.
    q0 = robot.home()
    j6 = robot.index("j6")
    target = robot.fk(robot.with_joints(q0, j6=robot.upper_limits[j6] + 0.3), "gripper")
    held = [n for n in robot.joint_names if n != "j6"]
    q = robot.ik(target, "gripper", q0=q0, fixed=held)
    assert q[j6] == pytest.approx(robot.upper_limits[j6] + 0.3 - 2 * np.pi, abs=1e-5)


def test_no_convergence_reports_best_error(robot: Robot) -> None:
    # Base and j1 held: a target beside the arm's plane, within reach, cannot be met.
    q0 = robot.home()
    T = robot.fk(q0, "hand")
    target = pin.SE3(T.rotation, T.translation + np.array([0.0, 0.3, 0.0]))
    held = (*robot.base_joint_names, "j1", "j6", *robot.finger_joint_names)
    with pytest.raises(NoIKSolution) as info:
        robot.ik(target, "hand", q0=q0, fixed=held, restarts=2)
    assert info.value.reason in ("no_convergence", "joint_limit")
    assert 0.0 < info.value.best_error_m <= 0.3 + 1e-9
