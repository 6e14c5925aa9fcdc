"""Where the hand's frames truly are: forward kinematics of the robot's model plus wavering.

The simulated arm uses the kinematics package's `Robot` (the same URDF the planner uses),
so the camera, laser and finger plates are where the model says, displaced together by the
hand's slow wavering (`bookbot_bt.drivers.sim.arm.Waver`) that the joint encoders do not see.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen

#: The frames fixed to the hand, which waver with it.
HAND_FRAMES = ("hand", "camera", "laser", "gripper", "finger_left_link", "finger_right_link")


@dataclass(frozen=True)
class HandPoses:
    """World poses (4 x 4, read-only) of the hand's frames and the two finger plates.

    Attributes:
        frames: by name (``HAND_FRAMES``).
        plate_left, plate_right: the centres of the finger plate boxes; each box spans the
            finger geometry's length, width, thickness along the pose's x, y, z.
        q: the model configuration they were computed at (read-only).
    """

    frames: dict[str, FloatArray]
    plate_left: FloatArray
    plate_right: FloatArray
    q: FloatArray

    def __getitem__(self, name: str) -> FloatArray:
        return self.frames[name]


class HandModel:
    """Forward kinematics of the hand frames for the simulated devices' state."""

    def __init__(self, robot: Any) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()  # our own, the planner keeps its own
        self.ids = {name: int(robot.model.getFrameId(name)) for name in HAND_FRAMES}
        self._base = list(robot.base_indices)
        self._arm = list(robot.arm_indices)
        self._fingers = list(robot.finger_indices)
        geometry = robot.finger_geometry
        self.geometry = geometry
        self.camera_error: FloatArray | None = None
        self._plate_offsets = {
            "left": np.array([geometry.length_m / 2, 0.0, geometry.thickness_m / 2]),
            "right": np.array([geometry.length_m / 2, 0.0, -geometry.thickness_m / 2]),
        }

    def poses(
        self,
        base: Pose2D,
        arm: FloatArray,
        gripper_width_m: float,
        waver: FloatArray,
        waver_rotation: FloatArray | None = None,
    ) -> HandPoses:
        """The hand frames at a base pose, arm angles and opening, displaced by ``waver``
        and turned by ``waver_rotation`` (a rotation vector, world) about the wrist.

        ``camera_error`` (a 4 x 4 in the camera frame) is where the camera really sits on
        the hand compared with the robot description (a calibration error)."""
        q = np.zeros(self.model.nq)
        q[self._base] = (base.x, base.y, base.yaw)
        q[self._arm] = arm
        q[self._fingers] = 0.5 * gripper_width_m
        q.setflags(write=False)
        pin.framesForwardKinematics(self.model, self.data, q)
        frames: dict[str, FloatArray] = {}
        turn = np.eye(3)
        if waver_rotation is not None and np.any(waver_rotation):
            turn = pin.exp3(np.asarray(waver_rotation, dtype=np.float64))
        wrist = np.array(self.data.oMf[self.ids["hand"]].translation)
        for name, fid in self.ids.items():
            M = self.data.oMf[fid]
            T = np.eye(4)
            T[:3, :3] = turn @ M.rotation
            T[:3, 3] = wrist + turn @ (M.translation - wrist) + waver
            if name == "camera" and self.camera_error is not None:
                T = T @ self.camera_error
            T.setflags(write=False)
            frames[name] = T
        plates = []
        for side in ("left", "right"):
            T_link = frames[f"finger_{side}_link"]
            T = np.array(T_link)
            T[:3, 3] = T_link[:3, 3] + T_link[:3, :3] @ self._plate_offsets[side]
            plates.append(frozen(T))
        return HandPoses(frames, plates[0], plates[1], q)
