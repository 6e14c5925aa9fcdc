"""The robot description as text: the kinematic tree, limits, frames and bodies."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.robot import Robot


def _joint_kind(robot: Robot, joint_id: int) -> str:
    name = str(robot.model.joints[joint_id].shortname())
    kinds = {
        "JointModelPX": "prismatic x",
        "JointModelPY": "prismatic y",
        "JointModelPZ": "prismatic z",
        "JointModelRX": "revolute x",
        "JointModelRY": "revolute y",
        "JointModelRZ": "revolute z",
    }
    if name in kinds:
        return kinds[name]
    if name.startswith("JointModelPrismaticUnaligned"):
        axis = np.asarray(robot.model.joints[joint_id].extract().axis)
        k = int(np.argmax(np.abs(axis)))
        return f"prismatic {'-' if axis[k] < 0 else ''}{'xyz'[k]}"
    return name.removeprefix("JointModel")


def _xyz(vector: np.ndarray, digits: int = 3) -> str:
    return "(" + ", ".join(f"{v:+.{digits}f}" for v in vector) + ")"


def _rpy_deg(rotation: np.ndarray) -> str:
    return "(" + ", ".join(f"{np.degrees(v):+.1f}" for v in pin.rpy.matrixToRpy(rotation)) + ")"


def describe(robot: Robot) -> str:
    """The kinematic tree (joints with limits, then frames and collision bodies)."""
    model = robot.model
    lines = [f"robot {model.name!r} from {robot.source}", "", "kinematic tree (q order):"]
    depth = {0: 0}
    for joint_id in range(1, model.njoints):
        parent = int(model.parents[joint_id])
        depth[joint_id] = depth[parent] + 1
        i = robot.index(model.names[joint_id])
        lo, hi, v = robot.lower_limits[i], robot.upper_limits[i], robot.joint_velocity_limits[i]
        kind = _joint_kind(robot, joint_id)
        if kind.startswith("revolute"):
            limits = (
                f"[{np.degrees(lo):+7.1f}, {np.degrees(hi):+7.1f}] deg  {np.degrees(v):6.1f} deg/s"
            )
        else:
            limits = f"[{lo:+7.3f}, {hi:+7.3f}] m    {v:6.3f} m/s"
        placement = model.jointPlacements[joint_id]
        name = "  " * (depth[joint_id] - 1) + model.names[joint_id]
        lines.append(
            f"  q[{i:2d}] {name:<34} {kind:<12} {limits}"
            f"  at {_xyz(placement.translation)} from {model.names[parent]}"
        )
    lines += ["", "frames (pose in the parent joint, xyz m, rpy deg):"]
    for frame in model.frames:
        if frame.name == "universe" or frame.name in robot.joint_names:
            continue
        kind = str(frame.type).rsplit(".", 1)[-1].lower()
        if kind not in ("op_frame", "body") and not frame.name.endswith(
            ("hand", "camera", "laser")
        ):
            continue
        lines.append(
            f"  {frame.name:<18} on {model.names[frame.parentJoint]:<13}"
            f" {_xyz(frame.placement.translation)} {_rpy_deg(frame.placement.rotation)}"
        )
    lines += ["", "collision bodies (boxes, size m):"]
    for geometry in robot.collision_model.geometryObjects:
        size = 2 * np.asarray(geometry.geometry.halfSide)
        lines.append(
            f"  {geometry.name:<22} on {model.names[geometry.parentJoint]:<13} {_xyz(size)}"
        )
    g = robot.finger_geometry
    lines += [
        "",
        f"gripper: plates {g.thickness_m * 1e3:.1f} mm thick, {g.length_m * 1e3:.0f} mm long, "
        f"{g.width_m * 1e3:.0f} mm wide; opening 0 to {g.max_opening_m * 1e3:.0f} mm",
        f"laser: {robot.laser_baseline_m * 1e3:.0f} mm below the camera, tilted "
        f"{np.degrees(robot.laser_tilt_rad):.1f} deg up",
    ]
    return "\n".join(lines) + "\n"
