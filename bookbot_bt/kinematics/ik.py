"""Inverse kinematics: damped least squares on the SE(3) error, inside the joint limits.

Each iteration takes the frame's error ``log6(oMf^-1 target)`` and its Jacobian in the
frame (Pinocchio's ``Jlog6`` times the local frame Jacobian) over the free joints, steps
with Levenberg-Marquardt damping that shrinks as the error does, and clamps to the joint
limits. An attempt that stalls is restarted from seeded random configurations, so a call
is deterministic. A failure says why: the target is beyond the arm's reach from its
shoulder (when the base is fixed), a joint sits at a limit in the best attempt, or the
solver did not converge.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.errors import NoIKSolution
from bookbot_bt.kinematics.robot import FloatArray, frozen

if TYPE_CHECKING:
    from bookbot_bt.kinematics.robot import Robot

#: Largest joint step of one iteration (rad or m); keeps the linearisation honest.
MAX_STEP = 0.4
#: q0 counts as near the target within these errors, and gets the full iteration budget.
NEAR_M = 0.05
NEAR_RAD = 0.3
#: Iteration caps of a closed-form seed (or a far q0) and of a random restart.
SEED_ITERATIONS = 25
RANDOM_ITERATIONS = 30
#: Ranks seeds by error (m + rad) plus this times their joint distance from q0 (rad).
SEED_DISTANCE_WEIGHT = 0.02
#: Starting values of j6 for the second round of closed-form seeds (rad).
SWING_SEEDS = (-2.0, -1.0, 0.0, 1.0, 2.0)
#: Half-width of the random base perturbation used for restarts (m, rad).
BASE_RESTART_SPREAD = 0.3


@functools.lru_cache(maxsize=256)
def _chain_reach_m(robot: Robot, frame_id: int, from_joint: int) -> float:
    """Upper bound of the distance from joint ``from_joint``'s origin to the frame."""
    model = robot.model
    frame = model.frames[frame_id]
    reach = float(np.linalg.norm(frame.placement.translation))
    joint = frame.parentJoint
    while joint > from_joint:
        reach += float(np.linalg.norm(model.jointPlacements[joint].translation))
        joint = model.parents[joint]
    return reach


def _out_of_reach(robot: Robot, target: Any, frame_id: int, q: FloatArray, free: list[int]) -> str:
    """A description when the target is certainly beyond reach, else ""."""
    model = robot.model
    base_free = any(i in free for i in robot.base_indices)
    shoulder = model.getJointId("j2")
    if not _on_chain(robot, frame_id, shoulder):
        return ""
    pin.forwardKinematics(model, robot.data, q)
    origin = robot.data.oMi[shoulder].translation
    reach = _chain_reach_m(robot, frame_id, shoulder)
    offset = target.translation - origin
    if base_free:
        if abs(offset[2]) > reach:
            return (
                f"target {target.translation[2]:.3f} m high, the arm reaches "
                f"{origin[2] - reach:.3f} to {origin[2] + reach:.3f} m"
            )
        return ""
    distance = float(np.linalg.norm(offset))
    if distance > reach:
        return f"target {distance:.3f} m from the shoulder, the arm reaches {reach:.3f} m"
    return ""


def _on_chain(robot: Robot, frame_id: int, joint: int) -> bool:
    current = robot.model.frames[frame_id].parentJoint
    while current > 0:
        if current == joint:
            return True
        current = robot.model.parents[current]
    return False


def _attempt(
    robot: Robot,
    target: Any,
    frame_id: int,
    q: np.ndarray,
    free: list[int],
    tol_m: float,
    tol_rad: float,
    max_iterations: int,
) -> tuple[np.ndarray, float, float, bool]:
    model, data = robot.model, robot.data
    columns: slice | list[int] = (
        slice(free[0], free[-1] + 1) if free == list(range(free[0], free[-1] + 1)) else free
    )
    lower = robot.lower_limits[columns]
    upper = robot.upper_limits[columns]
    revolute = robot.revolute_mask[columns]
    best_q, best_m, best_rad = q.copy(), np.inf, np.inf
    diagonal = np.diag_indices(6)
    tol_m2, tol_rad2 = tol_m * tol_m, tol_rad * tol_rad
    for _ in range(max_iterations):
        pin.computeJointJacobians(model, data, q)
        iMd = pin.updateFramePlacement(model, data, frame_id).actInv(target)
        err = pin.log6(iMd).vector
        err_m2 = float(err[:3] @ err[:3])
        err_rad2 = float(err[3:] @ err[3:])
        err_m, err_rad = math.sqrt(err_m2), math.sqrt(err_rad2)
        if err_m + err_rad < best_m + best_rad:
            best_q, best_m, best_rad = q.copy(), err_m, err_rad
        if err_m2 < tol_m2 and err_rad2 < tol_rad2:
            return q, err_m, err_rad, True
        Je = pin.Jlog6(iMd) @ pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)[:, columns]
        damping = 1e-6 + 1e-2 * (err_m2 + err_rad2)
        values = q[columns]
        A = Je @ Je.T
        A[diagonal] += damping
        step = Je.T @ np.linalg.solve(A, err)
        at_bound = (values <= lower) | (values >= upper)
        if at_bound.any():
            step = _active_set_step(Je, err, damping, values, lower, upper, step)
        largest = float(np.max(np.abs(step)))
        if largest > MAX_STEP:
            step *= MAX_STEP / largest
        moved = values + step
        if ((moved < lower) | (moved > upper)).any():
            moved = _into_limits(moved, lower, upper, revolute)
        q[columns] = moved
    return best_q, best_m, best_rad, False


def _active_set_step(
    Je: np.ndarray,
    err: np.ndarray,
    damping: float,
    values: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    step: np.ndarray,
) -> np.ndarray:
    """The step with the joints that sit on a limit and would pass it held still."""
    active = np.ones(values.size, dtype=bool)
    for _ in range(3):
        blocked = active & (((values <= lower) & (step < 0.0)) | ((values >= upper) & (step > 0.0)))
        if not blocked.any():
            break
        active &= ~blocked
        Ja = Je[:, active]
        step = np.zeros(values.size)
        A = Ja @ Ja.T
        A[np.diag_indices(6)] += damping
        step[active] = Ja.T @ np.linalg.solve(A, err)
    return step


def _into_limits(
    values: np.ndarray, lower: np.ndarray, upper: np.ndarray, revolute: np.ndarray
) -> np.ndarray:
    """Wrap revolute angles by whole turns toward their range, then clamp to the limits."""
    out = values.copy()
    if revolute.any():
        v, lo, hi = out[revolute], lower[revolute], upper[revolute]
        wrapped = lo + np.mod(v - lo, 2 * np.pi)
        # Past the upper limit after wrapping: the turn below may be nearer the range.
        below = wrapped - 2 * np.pi
        use_below = (wrapped > hi) & ((wrapped - hi) > (lo - below))
        wrapped = np.where(use_below, below, wrapped)
        outside = (v < lo) | (v > hi)
        out[revolute] = np.where(outside, wrapped, v)
    clipped: np.ndarray = np.clip(out, lower, upper)
    return clipped


def solve_ik(
    robot: Robot,
    target: Any,
    frame: str,
    q0: FloatArray,
    *,
    fixed: tuple[str, ...] = (),
    tol_m: float = 1e-5,
    tol_rad: float = 1e-5,
    max_iterations: int = 60,
    restarts: int = 40,
    seed: int = 0,
) -> FloatArray:
    """See `Robot.ik`."""
    frame_id = robot.frame_id(frame)
    fixed_indices = {robot.index(name) for name in fixed}
    free = [i for i in range(robot.model.nq) if i not in fixed_indices]
    start = np.clip(np.array(q0, dtype=np.float64), robot.lower_limits, robot.upper_limits)
    start[list(fixed_indices)] = np.asarray(q0)[list(fixed_indices)]
    reach = _out_of_reach(robot, target, frame_id, start, free)
    if reach:
        raise NoIKSolution("out_of_reach", np.inf, frame=frame, detail=reach)
    rng = np.random.default_rng(seed)
    best: tuple[np.ndarray, float, float] | None = None
    for q, cap in _starts(robot, target, frame_id, start, free, fixed_indices, restarts, rng):
        q, err_m, err_rad, ok = _attempt(
            robot, target, frame_id, q, free, tol_m, tol_rad, min(cap, max_iterations)
        )
        if ok:
            return frozen(q)
        if best is None or err_m + err_rad < best[1] + best[2]:
            best = (q.copy(), err_m, err_rad)
    assert best is not None
    q_best, err_m, err_rad = best
    total = err_m + err_rad
    for i in free:
        span = robot.upper_limits[i] - robot.lower_limits[i]
        for bound, side in ((robot.lower_limits[i], "lower"), (robot.upper_limits[i], "upper")):
            if abs(q_best[i] - bound) < 1e-6 * max(span, 1.0) and _moves_frame(robot, i, frame_id):
                name = robot.joint_names[i]
                raise NoIKSolution(
                    "joint_limit",
                    total,
                    frame=frame,
                    joint=name,
                    detail=f"{name} at its {side} limit {bound:.4g}",
                    best_error_m=err_m,
                    best_error_rad=err_rad,
                    q_best=frozen(q_best),
                )
    raise NoIKSolution(
        "no_convergence",
        total,
        frame=frame,
        detail=f"best {err_m * 1e3:.3g} mm, {np.degrees(err_rad):.3g} deg",
        best_error_m=err_m,
        best_error_rad=err_rad,
        q_best=frozen(q_best),
    )


def _starts(
    robot: Robot,
    target: Any,
    frame_id: int,
    start: np.ndarray,
    free: list[int],
    fixed: set[int],
    restarts: int,
    rng: np.random.Generator,
) -> Iterator[tuple[np.ndarray, int]]:
    """Starting points and their iteration caps.

    q0 itself with the full budget when it is near the target; then the closed-form
    seeds (and a far q0), best first; then random ones.
    """
    pin.forwardKinematics(robot.model, robot.data, start)
    current = pin.updateFramePlacement(robot.model, robot.data, frame_id)
    error = pin.log6(current.actInv(target))
    near = np.linalg.norm(error.linear) < NEAR_M and np.linalg.norm(error.angular) < NEAR_RAD
    if near:
        yield start.copy(), 1 << 30
    seeds = robot.seeder.seeds(target, frame_id, start, fixed)
    lower, upper = robot.lower_limits, robot.upper_limits
    free_mask = np.zeros(start.size, dtype=bool)
    free_mask[free] = True
    seeds = [_into_limits(q, lower, upper, robot.revolute_mask & free_mask) for q in seeds]
    if not near:
        seeds.append(start.copy())
    # Nearly exact seeds first; among those, the one nearest q0 (the same posture family).
    seeds.sort(
        key=lambda q: (
            _error(robot, target, frame_id, q)
            + SEED_DISTANCE_WEIGHT * float(np.sum(np.abs(q - start)))
        )
    )
    for q in seeds:
        yield q, SEED_ITERATIONS
    # The wrist centre of a gripper-side frame depends on j6: seed again from other j6.
    j6 = robot.index("j6")
    if j6 in free and robot.seeder.chain(frame_id) == "gripper":
        for value in SWING_SEEDS:
            other = start.copy()
            other[j6] = value
            for q in robot.seeder.seeds(target, frame_id, other, fixed):
                yield (
                    _into_limits(q, lower, upper, robot.revolute_mask & free_mask),
                    SEED_ITERATIONS,
                )
    for _ in range(restarts):
        q = start.copy()
        for i in free:
            if i in robot.base_indices:
                q[i] = start[i] + rng.uniform(-BASE_RESTART_SPREAD, BASE_RESTART_SPREAD)
            else:
                q[i] = rng.uniform(lower[i], upper[i])
        yield q, RANDOM_ITERATIONS


def _error(robot: Robot, target: Any, frame_id: int, q: np.ndarray) -> float:
    """Position plus rotation error of the frame at ``q`` (m + rad)."""
    pin.forwardKinematics(robot.model, robot.data, q)
    err = pin.log6(pin.updateFramePlacement(robot.model, robot.data, frame_id).actInv(target))
    return float(np.linalg.norm(err.linear) + np.linalg.norm(err.angular))


def _moves_frame(robot: Robot, index: int, frame_id: int) -> bool:
    joint = next(j for j in range(1, robot.model.njoints) if robot.model.idx_qs[j] == index)
    return _on_chain(robot, frame_id, joint)
