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

from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from bookbot_bt.kinematics.robot import Robot

#: Fixed-point rounds for j6 (the wrist point moves with it).
SWING_ROUNDS = 3


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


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
        self.base_joint = int(model.parents[self.jid["j1"]])

    def _chain(self, frame_id: int) -> str:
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
        chain = self._chain(frame_id)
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
        if chain == "hand":
            return self._solve(T_j1_parent, T_j1_parent, chain, shoulder_flip, elbow, wrist)
        P6_inverse = self.P6.inverse()
        angles: list[float] = []
        for _ in range(SWING_ROUNDS):
            T_hand = T_j1_parent * pin.SE3(_rz(-j6), np.zeros(3)) * P6_inverse
            angles = self._solve(T_hand, T_j1_parent, chain, shoulder_flip, elbow, wrist)
            j6 = angles[5]
        return angles

    def _solve(
        self,
        T_hand: Any,
        T_parent: Any,
        chain: str,
        shoulder_flip: bool,
        elbow: float,
        wrist: float,
    ) -> list[float]:
        # The wrist centre: j5's origin, on j4's axis, a3 + d5 from the elbow.
        v = np.asarray(T_hand.translation) - self.shoulder
        j1 = float(np.arctan2(v[1], v[0]))
        r = float(np.hypot(v[0], v[1]))
        if shoulder_flip:
            j1 = j1 + np.pi if j1 < 0 else j1 - np.pi
            r = -r
        z = float(v[2])
        a3 = self.a3 + self.d5
        c3 = (r * r + z * z - self.a2**2 - a3**2) / (2 * self.a2 * a3)
        t3 = elbow * float(np.arccos(np.clip(c3, -1.0, 1.0)))
        inner = np.arctan2(a3 * np.sin(t3), self.a2 + a3 * np.cos(t3))
        t2 = float(np.arctan2(z, r) - inner)
        j2, j3 = -t2, -t3
        R_link3 = _rz(j1) @ _ry(j2 + j3)
        if chain == "hand":
            # R = Rx(j4) Ry(j5)
            R = R_link3.T @ np.asarray(T_hand.rotation)
            return [
                j1,
                j2,
                j3,
                float(np.arctan2(R[2, 1], R[1, 1])),
                float(np.arctan2(R[0, 2], R[0, 0])),
                0.0,
            ]
        # R = Rx(j4) Ry(j5) Rz(j6), X-Y-Z angles (P6 carries no rotation here).
        R = R_link3.T @ np.asarray(T_parent.rotation) @ self.P6.rotation.T
        j5 = float(np.arcsin(np.clip(R[0, 2], -1.0, 1.0)))
        if wrist < 0:
            j5 = (np.pi - j5) if j5 >= 0 else (-np.pi - j5)
        cb = np.cos(j5)
        j4 = float(np.arctan2(-R[1, 2] / cb, R[2, 2] / cb))
        j6 = float(np.arctan2(-R[0, 1] / cb, R[0, 0] / cb))
        return [j1, j2, j3, j4, j5, j6]
