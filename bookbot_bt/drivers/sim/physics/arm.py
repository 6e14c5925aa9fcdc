"""The physics world's arm: the geometric arm's goals driving six position servos.

The goal logic is the geometric world's (`drivers.sim.arm.SimArm`: a synchronised smooth
move or a trajectory, each joint's speed within its limit); what it produces here is each
servo's goal position, not the joint angle. MuJoCo's position actuators (stiffness up to the
URDF's effort limit, `drivers.sim.physics.materials`) then move the joints against the
links' inertia and whatever the arm touches.

Wavering: the hand's slow wander (`drivers.sim.arm.Waver`, the same settings and seed as the
geometric world) is turned into joint offsets by the hand's Jacobian (damped least squares;
with ``waver_rot`` its rotation too, through the full 6-row Jacobian) and added to the
servo goals; the encoders report the joint angles less those offsets, as
the paper's arm wavers without its encoders seeing it.

A goal is done when its reference has ended and every joint has settled within
`SETTLED_RAD` of its goal. The load readings are the servos' torques over their limits
(MuJoCo's actuator forces), with the geometric world's noise and lag (``load_noise``,
``load_delay_ms``). A joint whose servo stays at its torque limit for ``overload_s`` trips
its overload error: the goal fails with the reading, and the servos hold where they are.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import numpy as np
import pinocchio as pin

from bookbot_bt.drivers.interfaces import DONE, FloatArray, failed
from bookbot_bt.drivers.sim.arm import GOAL_TOLERANCE_RAD, SimArm, Waver
from bookbot_bt.drivers.sim.geometry import frozen

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.physics.world import PhysicsWorld

#: A finished goal's joints must be this close to it, rad.
SETTLED_RAD = 4e-3
#: ... and this slow, rad/s.
SETTLED_RADPS = 0.05
#: A servo at this fraction of its effort limit is saturated.
SATURATED = 0.97
#: A goal whose reference ended and that has not settled this long after fails, s.
SETTLE_TIMEOUT_S = 2.0
#: Damping of the waver's least squares, m^2.
WAVER_DAMPING_M2 = 1e-6
#: How often the waver's Jacobian is recomputed, steps.
JACOBIAN_EVERY = 10


class JointWaver:
    """The hand's wavering as joint offsets: Cartesian waver through the hand's Jacobian."""

    def __init__(self, robot: Any, waver: Waver) -> None:
        self.waver = waver
        self.model = robot.model
        self.data = robot.model.createData()
        self.frame = int(robot.model.getFrameId("hand"))
        self.arm = list(robot.arm_indices)
        self.base = list(robot.base_indices)
        self._pinv: FloatArray | None = None
        self._count = 0

    def offsets(
        self, base: tuple[float, float, float], q_arm: FloatArray, t_s: float
    ) -> FloatArray:
        """The joint offsets (rad) that move the hand by the waver at time ``t_s``."""
        if self._pinv is None or self._count % JACOBIAN_EVERY == 0:
            q = np.zeros(self.model.nq)
            q[self.base] = base
            q[self.arm] = q_arm
            rows = 6 if self.waver.rotation_rad > 0.0 else 3
            J = pin.computeFrameJacobian(
                self.model, self.data, q, self.frame, pin.LOCAL_WORLD_ALIGNED
            )[:rows, self.arm]
            self._pinv = J.T @ np.linalg.inv(J @ J.T + WAVER_DAMPING_M2 * np.eye(rows))
        self._count += 1
        twist = self.waver.offset(t_s)
        if self.waver.rotation_rad > 0.0:
            twist = np.concatenate([twist, self.waver.rotation(t_s)])
        out: FloatArray = self._pinv @ twist
        return out


class PhysicsArm(SimArm):
    """The arm of the physics world: servo goals in, measured joints out."""

    def __init__(
        self, world: PhysicsWorld, start: FloatArray, waver: JointWaver, rng: np.random.Generator
    ) -> None:
        super().__init__(cast(Any, world), start, rng)
        self.physics = world
        self.joint_waver = waver
        #: servo goal minus the reference: the waver's offsets plus the encoders' calibration
        #: error (`PhysicsWorld.joint_offsets`), so the encoders read true angle less both
        self.offsets = np.array(world.joint_offsets, dtype=np.float64)
        self.limits = np.array(world.arm_effort_n_m)
        self._saturated_s = np.zeros(len(self._names))
        self._unsettled_s = 0.0

    # --- what the encoders report ------------------------------------------------------
    def joint_positions(self) -> FloatArray:
        return frozen(self.physics.arm_qpos() - self.offsets)

    def joint_velocities(self) -> FloatArray:
        return frozen(self.physics.arm_qvel())

    def joint_loads(self) -> FloatArray:
        noise = self.physics.settings.load_noise * self.rng.standard_normal(len(self._names))
        return frozen(np.clip(self._load + noise, -1.5, 1.5))

    def stop(self) -> None:
        super().stop()
        self.q = np.array(self.physics.arm_qpos() - self.offsets)

    def hold(self, q: FloatArray) -> None:
        """Servo goals set at once (placing the robot): no goal, offsets kept."""
        super().stop()
        self.q = np.array(q, dtype=np.float64)

    # --- simulation ------------------------------------------------------------------
    def command(self, t_s: float, dt_s: float, base: tuple[float, float, float]) -> FloatArray:
        """The servo goals for the step ending at ``t_s`` (the reference plus the waver)."""
        self.q = self.proposal(t_s, dt_s)
        self.qd = self._pending_qd.copy()  # the goal's own speed (its acceleration limit)
        self.offsets = self.joint_waver.offsets(base, self.q, t_s) + self.physics.joint_offsets
        out: FloatArray = self.q + self.offsets
        return out

    def observe(self, t_s: float, dt_s: float, torques: FloatArray) -> str:
        """Update the goal's status after a step; returns a stall's reason ("" if none)."""
        lag = self.physics.settings.load_delay_s
        k = 1.0 if lag <= 0 else min(1.0, dt_s / lag)
        self._load = self._load + k * (torques / self.limits - self._load)
        if self._goal is None or not self._status.running:
            self._saturated_s[:] = 0.0
            return ""
        saturated = np.abs(torques) >= SATURATED * self.limits
        self._saturated_s = np.where(saturated, self._saturated_s + dt_s, 0.0)
        worst = int(np.argmax(self._saturated_s))
        measured = self.physics.arm_qpos() - self.offsets
        overload_s = self.physics.settings.overload_s
        if self._saturated_s[worst] >= overload_s - 1e-9:
            short = float(self._goal[worst] - measured[worst])
            reason = (
                f"overload after {overload_s:.2f} s pressing: {self._names[worst]} at"
                f" {abs(float(torques[worst])):.1f} N m (its limit {self.limits[worst]:.0f}"
                f" N m), {abs(short):.3f} rad short of its goal"
            )
            self._fail(reason, measured)
            return reason
        ended = t_s >= self._t0 + self._duration - 1e-9
        if not ended or np.any(np.abs(self.q - self._goal) >= GOAL_TOLERANCE_RAD):
            self._unsettled_s = 0.0
            return ""
        error = np.abs(measured - self._goal)
        speed = np.abs(self.physics.arm_qvel())
        if np.all(error < SETTLED_RAD) and np.all(speed < SETTLED_RADPS):
            self._status = DONE
            self._goal = None
            self._trajectory = None
            self._unsettled_s = 0.0
            return ""
        self._unsettled_s += dt_s
        if self._unsettled_s >= SETTLE_TIMEOUT_S:
            j = int(np.argmax(error))
            reason = (
                f"{self._names[j]} did not settle: {float(error[j]):.3f} rad from its goal"
                f" at {abs(float(torques[j])):.1f} N m"
            )
            self._fail(reason, measured)
            return reason
        return ""

    def _fail(self, reason: str, measured: FloatArray) -> None:
        """The goal fails; the servos hold where the joints are."""
        self._goal = None
        self._trajectory = None
        self.qd = np.zeros(len(self._names))
        self.q = np.array(measured)
        self._unsettled_s = 0.0
        self._status = failed(reason)
