"""`bookbot bench kinematics`: IK time and success rate, and the time to plan an extraction.

IK is solved for ``--poses`` seeded random reachable poses: forward kinematics of random
configurations within the joint limits, solved from the home posture (not from the
answer), in two forms:

- ``hand`` with base and arm free, the issue's ``robot.ik(target, "hand", q0=...)``;
- ``gripper`` with the base held, the planner's arm-only six-joint IK.

A solve succeeds when it ends within the limits with a position error under 0.1 mm and
a rotation error under 0.05 deg. Plans are timed on ``--plans`` random scenes: a board
0.4 m to 1.1 m high, the scan pose in front of it, a target book 10 to 50 mm thick,
leaning up to 0.2 rad, 0 to 8 cm off the camera's axis, between two neighbours with
5 to 15 mm gaps; each plan is the whole extraction (seven phases, collision-checked) and
the return. Times are CPU time of this one-threaded process. Targets: IK median <= 1 ms,
success >= 99.9 %, whole extraction plan <= 50 ms; exit status 1 when one is missed.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from typing import Any

IK_MEDIAN_TARGET_MS = 1.0
IK_SUCCESS_TARGET = 0.999
PLAN_TARGET_MS = 50.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--poses", type=int, default=1000, help="IK targets per form (1000)")
    parser.add_argument("--plans", type=int, default=30, help="extraction scenes (30)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the poses and scenes (0)")


@dataclass(frozen=True)
class _Feature:
    y_left: float
    y_right: float
    spine_x: float
    lean: float
    thickness: float


def _feature(y_m: float, thickness_m: float, lean: float, spine_x_m: float) -> _Feature:
    import math

    width = thickness_m / math.cos(lean)
    return _Feature(y_m + width / 2, y_m - width / 2, spine_x_m, lean, thickness_m)


def _percentile(values: list[float], p: float) -> float:
    import numpy as np

    return float(np.percentile(np.asarray(values), p)) if values else float("nan")


def _ik_study(robot: Any, frame: str, base_fixed: bool, count: int, seed: int) -> dict[str, Any]:
    import numpy as np
    import pinocchio as pin

    from bookbot_bt.kinematics import NoIKSolution

    rng = np.random.default_rng(seed)
    fixed = (*robot.base_joint_names, *robot.finger_joint_names) if base_fixed else ()
    times_ms, successes, worst_m, worst_deg = [], 0, 0.0, 0.0
    reasons: dict[str, int] = {}
    for _ in range(count):
        q_true = rng.uniform(robot.lower_limits, robot.upper_limits)
        q_true[list(robot.base_indices)] = rng.uniform(-2.0, 2.0, 3)
        target = robot.fk(q_true, frame)
        q0 = np.array(robot.home(base=q_true[list(robot.base_indices)]))
        q0[list(robot.finger_indices)] = q_true[list(robot.finger_indices)]
        start = time.process_time()
        try:
            q = robot.ik(target, frame, q0=q0, fixed=fixed)
        except NoIKSolution as error:
            times_ms.append((time.process_time() - start) * 1e3)
            reasons[error.reason] = reasons.get(error.reason, 0) + 1
            continue
        times_ms.append((time.process_time() - start) * 1e3)
        err = pin.log6(robot.fk(q, frame).actInv(target))
        err_m = float(np.linalg.norm(err.linear))
        err_deg = float(np.degrees(np.linalg.norm(err.angular)))
        if robot.within_limits(q) and err_m < 1e-4 and err_deg < 0.05:
            successes += 1
            worst_m, worst_deg = max(worst_m, err_m), max(worst_deg, err_deg)
        else:
            reasons["inaccurate"] = reasons.get("inaccurate", 0) + 1
    return {
        "frame": frame,
        "base": "held" if base_fixed else "free",
        "poses": count,
        "median_ms": _percentile(times_ms, 50),
        "p95_ms": _percentile(times_ms, 95),
        "max_ms": max(times_ms) if times_ms else float("nan"),
        "success_rate": successes / count if count else float("nan"),
        "worst_position_mm": worst_m * 1e3,
        "worst_rotation_deg": worst_deg,
        "failures": reasons,
    }


def _plan_study(robot: Any, count: int, seed: int) -> dict[str, Any]:
    import numpy as np

    from bookbot_bt.kinematics import (
        PlanningError,
        ShelfModel,
        feature_box,
        plan_extraction,
        plan_return,
        plan_scan_pose,
        shelf_frame,
    )

    rng = np.random.default_rng(seed + 1)
    extraction_ms, return_ms, failures = [], [], []
    durations = []
    for k in range(count):
        z = float(rng.uniform(0.4, 1.1))
        T = shelf_frame(
            float(rng.uniform(-5, 5)),
            float(rng.uniform(-5, 5)),
            float(rng.uniform(-np.pi, np.pi)),
            z,
        )
        board = ShelfModel.board(T)
        scan = plan_scan_pose(robot, T, y_m=float(rng.uniform(-0.3, 0.3)), shelf=board)
        lean = float(rng.uniform(-0.2, 0.2))
        thickness = float(rng.uniform(0.01, 0.05))
        y = float(rng.uniform(-0.08, 0.08))
        book = _feature(y, thickness, lean, float(rng.uniform(0.24, 0.26)))
        boxes = []
        for side, name in ((1.0, "left"), (-1.0, "right")):
            gap = float(rng.uniform(0.005, 0.015))
            other = float(rng.uniform(0.015, 0.04))
            centre = y + side * (thickness / 2 + gap + other / 2) / np.cos(lean)
            neighbour = _feature(centre, other, lean, float(rng.uniform(0.24, 0.26)))
            boxes.append(feature_box(robot, neighbour, scan.T_world_camera, T, name))
        shelf = board.with_boxes(boxes)
        try:
            start = time.process_time()
            plan = plan_extraction(robot, scan.q, book, scan.T_world_camera, shelf)
            extraction_ms.append((time.process_time() - start) * 1e3)
            start = time.process_time()
            plan_return(robot, plan.q_end, book, scan.T_world_camera, shelf)
            return_ms.append((time.process_time() - start) * 1e3)
            durations.append(plan.duration_s)
        except PlanningError as error:
            failures.append(f"scene {k}: {error}")
    return {
        "scenes": count,
        "planned": len(extraction_ms),
        "extraction_median_ms": _percentile(extraction_ms, 50),
        "extraction_p95_ms": _percentile(extraction_ms, 95),
        "extraction_max_ms": max(extraction_ms) if extraction_ms else float("nan"),
        "return_median_ms": _percentile(return_ms, 50),
        "motion_median_s": _percentile(durations, 50),
        "failures": failures,
    }


def run(args: argparse.Namespace) -> int:
    from bookbot_bt.kinematics import Robot

    robot = Robot.load()
    robot.ik(robot.fk(robot.home(), "hand"), "hand")  # warm-up
    ik = [
        _ik_study(robot, "hand", False, args.poses, args.seed),
        _ik_study(robot, "gripper", True, args.poses, args.seed),
    ]
    plans = _plan_study(robot, args.plans, args.seed)
    checks = {
        "ik_median": all(s["median_ms"] <= IK_MEDIAN_TARGET_MS for s in ik),
        "ik_success": all(s["success_rate"] >= IK_SUCCESS_TARGET for s in ik),
        "plan_time": plans["extraction_max_ms"] <= PLAN_TARGET_MS and not plans["failures"],
    }
    if args.json:
        print(json.dumps({"ik": ik, "plans": plans, "targets_met": checks}, indent=2))
    else:
        print("IK on random reachable poses (CPU time)")
        print(
            f"  {'frame':<8} {'base':<5} {'poses':>6} {'median ms':>10} {'p95 ms':>8} "
            f"{'max ms':>8} {'success':>9} {'worst mm':>9} {'worst deg':>10}"
        )
        for s in ik:
            print(
                f"  {s['frame']:<8} {s['base']:<5} {s['poses']:>6} {s['median_ms']:>10.3f} "
                f"{s['p95_ms']:>8.3f} {s['max_ms']:>8.2f} {s['success_rate']:>9.2%} "
                f"{s['worst_position_mm']:>9.5f} {s['worst_rotation_deg']:>10.6f}"
                + (f"  failures {s['failures']}" if s["failures"] else "")
            )
        print(f"  targets: median <= {IK_MEDIAN_TARGET_MS} ms, success >= {IK_SUCCESS_TARGET:.1%}")
        print("Whole extraction plans (7 phases, collision-checked), then the return")
        print(
            f"  scenes {plans['scenes']}, planned {plans['planned']}; extraction median "
            f"{plans['extraction_median_ms']:.1f} ms, p95 {plans['extraction_p95_ms']:.1f} ms, "
            f"max {plans['extraction_max_ms']:.1f} ms (target <= {PLAN_TARGET_MS:.0f} ms); "
            f"return median {plans['return_median_ms']:.1f} ms; "
            f"motion {plans['motion_median_s']:.1f} s"
        )
        for failure in plans["failures"]:
            print(f"  failed: {failure}")
        print("targets met: " + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in checks.items()))
    return 0 if all(checks.values()) else 1
