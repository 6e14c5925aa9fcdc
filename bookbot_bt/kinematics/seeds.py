"""Closed-form starting points for IK, from the arm's structure.

The arm is yaw (j1), two pitches (j2, j3) in one vertical plane, then a roll about the
forearm (j4), a wrist pitch (j5) and the swing about the hand's z (j6); the links run
along x. For a target of a frame on the hand or the gripper this gives the wrist centre
(j5's origin, on j4's axis), then j1 (two shoulder branches), j2 and j3 (two elbow
branches) by the planar two-link solution, and the wrist angles by Euler decomposition
(two wrist branches when j6 is free; j6 itself by a few fixed-point rounds, since the
wrist centre depends on it). The
seeds are close to exact, so the damped least-squares solver converges from them in a
few iterations on the branch that respects the joint limits.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from bookbot_bt.kinematics.robot import Robot

#: Fixed-point rounds for j6 (the wrist point moves with it).
SWING_ROUNDS = 3


class ArmSeeder:
    """Closed-form seeds for one robot (reads the link lengths from its model)."""

    def __init__(self, robot: Robot) -> None:
        model = robot.model
        self.robot = robot
        self.jid = {name: int(model.getJointId(name)) for name in robot.arm_joint_names}
        place = model.jointPlacements
        self.P1 = pin.SE3(place[self.jid["j1"]])
        self.shoulder = np.array(place[self.jid["j2"]].translation)
        self.a2 = float(place[self.jid["j3"]].translation[0])
        self.a3 = float(place[self.jid["j4"]].translation[0])
        self.d5 = float(place[self.jid["j5"]].translation[0])
        self.P6 = pin.SE3(place[self.jid["j6"]])
        self.d6 = float(self.P6.translation[0])
        self.base_joint = int(model.parents[self.jid["j1"]])

    def chain(self, frame_id: int) -> str:
        """ "hand" for a frame fixed to the hand, "gripper" past j6, "" otherwise."""
        model = self.robot.model
        joint = model.frames[frame_id].parentJoint
        while joint > 0:
            if joint == self.jid["j6"]:
                return "gripper"
            if joint == self.jid["j5"]:
                return "hand"
            joint = model.parents[joint]
        return ""

    def seeds(
        self, target: Any, frame_id: int, q0: np.ndarray, fixed: set[int]
    ) -> list[np.ndarray]:
        """Seeds for ``target`` of frame ``frame_id``; base and fingers as in ``q0``."""
        chain = self.chain(frame_id)
        if not chain:
            return []
        robot, model, data = self.robot, self.robot.model, self.robot.data
        pin.forwardKinematics(model, data, q0)
        pin.updateFramePlacement(model, data, frame_id)
        parent = self.jid["j6"] if chain == "gripper" else self.jid["j5"]
        T_parent_frame = data.oMi[parent].actInv(data.oMf[frame_id])
        T_world_j1 = data.oMi[self.base_joint] * self.P1
        T_j1_parent = T_world_j1.actInv(target * T_parent_frame.inverse())
        index = [robot.index(name) for name in robot.arm_joint_names]
        j6_start = float(q0[index[5]])
        wrists = (1.0, -1.0) if chain == "gripper" else (1.0,)
        count = 6 if chain == "gripper" else 5
        out = []
        for shoulder_flip in (False, True):
            for elbow in (1.0, -1.0):
                for wrist in wrists:
                    angles = self._branch(T_j1_parent, chain, shoulder_flip, elbow, wrist, j6_start)
                    q = q0.copy()
                    for k in range(count):
                        if index[k] not in fixed:
                            q[index[k]] = angles[k]
                    out.append(q)
        return out

    def _branch(
        self,
        T_j1_parent: Any,
        chain: str,
        shoulder_flip: bool,
        elbow: float,
        wrist: float,
        j6: float,
    ) -> list[float]:
        p = np.asarray(T_j1_parent.translation)
        R_parent = np.asarray(T_j1_parent.rotation)
        if chain == "hand":
            j1, j2, j3, R_link3 = self._arm(p, shoulder_flip, elbow)
            # R = Rx(j4) Ry(j5)
            R = R_link3.T @ R_parent
            return [j1, j2, j3, math.atan2(R[2, 1], R[1, 1]), math.atan2(R[0, 2], R[0, 0]), 0.0]
        d6 = self.d6
        angles: list[float] = []
        for _ in range(SWING_ROUNDS):
            # The hand's x is the gripper's x turned back by j6 about z.
            hand_x = R_parent[:, 0] * math.cos(j6) - R_parent[:, 1] * math.sin(j6)
            j1, j2, j3, R_link3 = self._arm(p - d6 * hand_x, shoulder_flip, elbow)
            # R = Rx(j4) Ry(j5) Rz(j6), X-Y-Z angles (j6's placement carries no rotation).
            R = R_link3.T @ R_parent
            j5 = math.asin(min(1.0, max(-1.0, float(R[0, 2]))))
            if wrist < 0:
                j5 = (math.pi - j5) if j5 >= 0 else (-math.pi - j5)
            cb = math.cos(j5)
            j4 = math.atan2(-R[1, 2] / cb, R[2, 2] / cb)
            j6 = math.atan2(-R[0, 1] / cb, R[0, 0] / cb)
            angles = [j1, j2, j3, j4, j5, j6]
        return angles

    def _arm(
        self, wrist_centre: np.ndarray, shoulder_flip: bool, elbow: float
    ) -> tuple[float, float, float, np.ndarray]:
        """j1, j2, j3 that put j5's origin on ``wrist_centre``, and link 3's rotation."""
        vx, vy, z = (float(c) for c in wrist_centre - self.shoulder)
        j1 = math.atan2(vy, vx)
        r = math.hypot(vx, vy)
        if shoulder_flip:
            j1 = j1 + math.pi if j1 < 0 else j1 - math.pi
            r = -r
        a2, a3 = self.a2, self.a3 + self.d5
        c3 = (r * r + z * z - a2 * a2 - a3 * a3) / (2 * a2 * a3)
        t3 = elbow * math.acos(min(1.0, max(-1.0, c3)))
        t2 = math.atan2(z, r) - math.atan2(a3 * math.sin(t3), a2 + a3 * math.cos(t3))
        j2, j3 = -t2, -t3
        c1, s1 = math.cos(j1), math.sin(j1)
        cp, sp = math.cos(j2 + j3), math.sin(j2 + j3)
        R_link3 = np.array([[c1 * cp, -s1, c1 * sp], [s1 * cp, c1, s1 * sp], [-sp, 0.0, cp]])
        return j1, j2, j3, R_link3
