"""The robot's kinematic model: Pinocchio model, frames, limits, FK and the device view.

```python
robot = Robot.load()                              # the shipped bookbot_bt/data/robot.urdf
q = robot.configuration(base=(x, y, yaw), arm=six_angles, gripper_width_m=0.03)
pose = robot.fk(q, "hand")                        # pin.SE3 in the world frame
base, arm, width = robot.split(q)
```
``q`` vectors are read-only numpy arrays in the model's order (``robot.joint_names``):
the base's planar pose (``base_x``, ``base_y``, ``base_yaw``), the arm ``j1``..``j6`` and the
two finger joints (each finger's inner face from the mid-plane, so the opening is their sum).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from bookbot_bt.errors import ConfigError
from bookbot_bt.kinematics.gripper import FingerGeometry

FloatArray = npt.NDArray[np.float64]

DEFAULT_URDF = Path(__file__).resolve().parent.parent / "data" / "robot.urdf"
BASE_JOINTS = ("base_x", "base_y", "base_yaw")
ARM_JOINTS = ("j1", "j2", "j3", "j4", "j5", "j6")
FINGER_JOINTS = ("finger_left", "finger_right")
#: The swing joint (the paper's joint 6).
SWING_JOINT = "j6"
#: The wrist roll that is turned by 90 degrees before the swing.
WRIST_ROLL_JOINT = "j4"
#: The arm's resting posture: tucked over the base, camera forward, gripper stowed.
HOME_ARM = (0.0, -1.2, 2.2, 0.0, -1.0, -np.pi / 2)


def frozen(values: Iterable[float] | FloatArray) -> FloatArray:
    """A read-only float64 copy."""
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class DeviceState:
    """A configuration in the devices' terms.

    Attributes:
        base: the base's pose (x m, y m, yaw rad) in the world frame.
        arm: the six arm angles j1..j6 in rad (read-only).
        gripper_width_m: opening between the finger plates.
    """

    base: tuple[float, float, float]
    arm: FloatArray
    gripper_width_m: float

    def __iter__(self) -> Any:
        return iter((self.base, self.arm, self.gripper_width_m))


class PerThread:
    """One Pinocchio work buffer (``pin.Data``, ``pin.GeometryData``) per thread.

    Pinocchio's algorithms write their results into the data they are given. The planners
    run in worker threads while the tick thread reads the same robot's kinematics, so a
    single shared buffer would let one call overwrite another's results half way (runs
    that do not repeat under load). Each thread gets its own, made on first use.
    """

    def __init__(self, make: Callable[[], Any]) -> None:
        self._make = make
        self._local = threading.local()

    def get(self) -> Any:
        """This thread's buffer."""
        data = getattr(self._local, "data", None)
        if data is None:
            data = self._local.data = self._make()
        return data


class Robot:
    """The Pinocchio model of the robot with its collision geometry and named frames.

    ``data`` is the calling thread's own ``pin.Data`` (see `PerThread`): kinematics may be
    called from the tick and from worker threads at once.
    """

    def __init__(self, model: Any, collision_model: Any, source: str) -> None:
        self.model = model
        self.collision_model = collision_model
        self.source = source
        self._data = PerThread(model.createData)
        self.joint_names: tuple[str, ...] = tuple(model.names[1:])
        for name in (*BASE_JOINTS, *ARM_JOINTS, *FINGER_JOINTS):
            if name not in self.joint_names:
                raise ConfigError(f"the robot description has no joint {name!r}", source=source)
        if model.nq != model.nv or model.nq != len(self.joint_names):
            raise ConfigError("every joint must have one degree of freedom", source=source)
        self.base_joint_names = BASE_JOINTS
        self.arm_joint_names = ARM_JOINTS
        self.finger_joint_names = FINGER_JOINTS
        self._index = {
            name: model.joints[model.getJointId(name)].idx_q for name in self.joint_names
        }
        self.base_indices = tuple(self._index[name] for name in BASE_JOINTS)
        self.arm_indices = tuple(self._index[name] for name in ARM_JOINTS)
        self.finger_indices = tuple(self._index[name] for name in FINGER_JOINTS)
        self.lower_limits = frozen(model.lowerPositionLimit)
        self.upper_limits = frozen(model.upperPositionLimit)
        self.joint_velocity_limits = frozen(model.velocityLimit)
        self.velocity_limits = frozen(model.velocityLimit[list(self.arm_indices)])
        self.revolute_mask = frozen(
            [
                model.joints[model.getJointId(n)].shortname().startswith("JointModelR")
                for n in self.joint_names
            ]
        ).astype(bool)
        self.frame_names: tuple[str, ...] = tuple(
            frame.name for frame in model.frames if frame.name != "universe"
        )
        self.finger_geometry = self._finger_geometry()
        from bookbot_bt.kinematics.seeds import ArmSeeder

        self.seeder = ArmSeeder(self)
        self.max_gripper_opening_m = self.finger_geometry.max_opening_m

    @property
    def data(self) -> Any:
        """The calling thread's Pinocchio data of the model."""
        return self._data.get()

    @classmethod
    def load(cls, path: str | Path | None = None) -> Robot:
        """Load a robot description (URDF); None loads the shipped one."""
        file = Path(path) if path is not None else DEFAULT_URDF
        if not file.is_file():
            raise ConfigError("no such robot description", source=str(file))
        try:
            model, collision_model, _ = pin.buildModelsFromUrdf(str(file))
        except (ValueError, RuntimeError) as error:
            raise ConfigError(f"cannot parse the URDF: {error}", source=str(file)) from error
        return cls(model, collision_model, str(file))

    # --- names and indices -------------------------------------------------------------
    def index(self, joint: str) -> int:
        """Position of ``joint`` in q."""
        try:
            return int(self._index[joint])
        except KeyError:
            raise KeyError(f"no joint {joint!r}; joints: {', '.join(self.joint_names)}") from None

    def frame_id(self, frame: str) -> int:
        """Pinocchio's id of a named frame."""
        if frame not in self.frame_names:
            raise KeyError(f"no frame {frame!r}; frames: {', '.join(self.frame_names)}")
        return int(self.model.getFrameId(frame))

    # --- configurations ----------------------------------------------------------------
    def configuration(
        self,
        base: Sequence[float] | FloatArray = (0.0, 0.0, 0.0),
        arm: Sequence[float] | FloatArray = HOME_ARM,
        gripper_width_m: float = 0.0,
    ) -> FloatArray:
        """The q of a base pose, six arm angles and a gripper opening (read-only)."""
        if len(base) != 3 or len(arm) != 6:
            raise ValueError("base needs (x, y, yaw) and arm six angles")
        q = np.zeros(self.model.nq)
        q[list(self.base_indices)] = base
        q[list(self.arm_indices)] = arm
        q[list(self.finger_indices)] = 0.5 * float(gripper_width_m)
        return frozen(q)

    def split(self, q: Sequence[float] | FloatArray) -> DeviceState:
        """The device view of ``q``: base pose, arm angles and gripper opening."""
        q = self.check_q(q)
        base = tuple(float(q[i]) for i in self.base_indices)
        return DeviceState(
            (base[0], base[1], base[2]),
            frozen(q[list(self.arm_indices)]),
            float(sum(q[i] for i in self.finger_indices)),
        )

    def home(self, base: Sequence[float] | FloatArray = (0.0, 0.0, 0.0)) -> FloatArray:
        """The resting posture at a base pose, gripper closed."""
        return self.configuration(base, HOME_ARM, 0.0)

    def with_joints(self, q: FloatArray, **values: float) -> FloatArray:
        """A copy of ``q`` with some joints set by name (read-only)."""
        out = np.array(q, dtype=np.float64)
        for name, value in values.items():
            out[self.index(name)] = value
        return frozen(out)

    def check_q(self, q: Sequence[float] | FloatArray) -> FloatArray:
        """``q`` as a float array of the right size, or a ValueError."""
        array = np.asarray(q, dtype=np.float64)
        if array.shape != (self.model.nq,):
            raise ValueError(f"q must have {self.model.nq} values, got shape {array.shape}")
        return array

    def within_limits(self, q: FloatArray, tol: float = 1e-9) -> bool:
        """Whether every joint of ``q`` is within its position limits."""
        return bool(np.all(q >= self.lower_limits - tol) and np.all(q <= self.upper_limits + tol))

    def clamp(self, q: FloatArray) -> FloatArray:
        """``q`` clamped to the position limits (read-only)."""
        return frozen(np.clip(q, self.lower_limits, self.upper_limits))

    # --- kinematics --------------------------------------------------------------------
    def fk(self, q: Sequence[float] | FloatArray, frame: str) -> Any:
        """Pose (pin.SE3) of ``frame`` in the world frame at ``q``."""
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, self.check_q(q))
        return pin.SE3(self.data.oMf[fid])

    def fk_all(self, q: Sequence[float] | FloatArray) -> dict[str, Any]:
        """Poses of every named frame at ``q``."""
        pin.framesForwardKinematics(self.model, self.data, self.check_q(q))
        return {f.name: pin.SE3(self.data.oMf[i]) for i, f in enumerate(self.model.frames)}

    def jacobian(self, q: Sequence[float] | FloatArray, frame: str) -> FloatArray:
        """Jacobian (6, nq) of ``frame``: linear then angular velocity, in world axes.

        The linear part is the velocity of the frame's origin.
        """
        fid = self.frame_id(frame)
        J = pin.computeFrameJacobian(
            self.model, self.data, self.check_q(q), fid, pin.LOCAL_WORLD_ALIGNED
        )
        return frozen(J)

    def ik(
        self,
        target: Any,
        frame: str,
        *,
        q0: Sequence[float] | FloatArray | None = None,
        fixed: Iterable[str] = (),
        tol_m: float = 1e-5,
        tol_rad: float = 1e-5,
        max_iterations: int = 60,
        restarts: int = 40,
        seed: int = 0,
    ) -> FloatArray:
        """Joint configuration that puts ``frame`` on ``target`` (pin.SE3, world frame).

        Args:
            target: wanted pose of the frame in the world.
            frame: a frame name (``robot.frame_names``).
            q0: where to start (default ``home()``); fixed joints keep their value from it.
            fixed: joints that must not move (e.g. the base joints, or "j6").
            tol_m, tol_rad: convergence thresholds on the position and rotation error.
            max_iterations: per attempt.
            restarts: further attempts from seeded random configurations.
            seed: of those random configurations (the same call gives the same answer).

        Returns:
            q within the joint limits (read-only).

        Raises:
            NoIKSolution: with the reason (out of reach, a joint limit, no convergence) and
                the best error reached.
        """
        from bookbot_bt.kinematics.ik import solve_ik

        start = self.home() if q0 is None else self.check_q(q0)
        return solve_ik(
            self,
            target,
            frame,
            start,
            fixed=tuple(fixed),
            tol_m=tol_m,
            tol_rad=tol_rad,
            max_iterations=max_iterations,
            restarts=restarts,
            seed=seed,
        )

    # --- the gripper -------------------------------------------------------------------
    def _finger_geometry(self) -> FingerGeometry:
        plate = None
        for geometry in self.collision_model.geometryObjects:
            if geometry.name.startswith("finger_left_link"):
                plate = geometry
        if plate is None:
            raise ConfigError("the left finger has no collision box", source=self.source)
        half = np.asarray(plate.geometry.halfSide, dtype=np.float64)
        joint = self.model.getJointId("finger_left")
        offset = float(self.model.jointPlacements[joint].translation[0])
        upper = float(self.upper_limits[self._index["finger_left"]])
        upper += float(self.upper_limits[self._index["finger_right"]])
        return FingerGeometry(
            thickness_m=float(2 * half[2]),
            length_m=float(2 * half[0]),
            width_m=float(2 * half[1]),
            base_offset_m=offset,
            max_opening_m=upper,
        )

    def finger_plate_poses(self, q: Sequence[float] | FloatArray) -> tuple[Any, Any]:
        """World poses (pin.SE3) of the left and right plate boxes' centres at ``q``.

        Each plate is a box of ``finger_geometry`` (length x width x thickness along the
        pose's x, y, z axes).
        """
        frames = self.fk_all(q)
        g = self.finger_geometry
        out = []
        for name, sign in (("finger_left_link", 1.0), ("finger_right_link", -1.0)):
            centre = pin.SE3(np.eye(3), np.array([g.length_m / 2, 0.0, sign * g.thickness_m / 2]))
            out.append(frames[name] * centre)
        return out[0], out[1]

    # --- the sensor on the hand ------------------------------------------------------------
    @property
    def T_camera_laser(self) -> Any:
        """The laser projector's pose in the camera frame (fixed, from the description)."""
        frames = self.fk_all(self.home())
        return frames["camera"].actInv(frames["laser"])

    @property
    def laser_baseline_m(self) -> float:
        """D of SENSOR.md: how far below the camera the projector sits."""
        return float(-self.T_camera_laser.translation[2])

    @property
    def laser_tilt_rad(self) -> float:
        """L of SENSOR.md: the light sheet's tilt up toward the optical axis."""
        direction = self.T_camera_laser.rotation[:, 0]
        return float(np.arctan2(direction[2], direction[0]))
