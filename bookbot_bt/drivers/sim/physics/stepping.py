"""The physics world's time: MuJoCo steps where something can touch, long kinematic steps
where nothing can, and the generated shelves' settling before time 0.

Functions of `drivers.sim.physics.world.PhysicsWorld` (its methods call them). Each
physics step of `materials.TIMESTEP_S` sets the base's pose (kinematic), writes the arm's
and fingers' servo goals, integrates and reads the goals' statuses back. While no book is
awake or held and no geom of the robot has anything within `materials.CLEARANCE_M`, the
robot moves kinematically instead, in steps of `CLEAR_STEP_S`, or of `QUIET_STEP_S` with
the fingers far from every shelf (as the geometric world does). Resting books fall asleep
(MuJoCo's island sleeping) and cost nothing until something touches them.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from bookbot_bt.drivers.sim.common import QUIET_STEP_S
from bookbot_bt.drivers.sim.geometry import FloatArray, lean_of
from bookbot_bt.drivers.sim.physics.materials import CLEAR_STEP_S, CLEARANCE_M, TIMESTEP_S

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.physics.world import PhysicsWorld

#: How long the generated shelves may settle before time 0, s (simulated), in steps of
#: SETTLE_STEP_S (the world's own: at twice it, the contacts' time constant, clamped to
#: twice the step, softens and let rows fall that stand at the world's step).
SETTLE_S = 4.0
SETTLE_STEP_S = TIMESTEP_S
#: Physics steps before the robot's surroundings are looked at again after something was near.
RECHECK_STEPS = 10
#: The books' places are brought up to date (and their changes logged) every this many steps.
SYNC_EVERY = 25
#: A settling book that moved more than this, or tipped more than SETTLE_TIP_RAD, is logged.
SETTLE_MOVED_M = 0.001
SETTLE_TIP_RAD = math.radians(2.0)


def step_to(world: PhysicsWorld, now_s: float) -> None:
    """Advance the whole world to clock time ``now_s`` (earlier times are ignored)."""
    while world.now_s < now_s - 1e-9:
        quiet_s = _quiet_s(world)
        if quiet_s > 0.0:
            _kinematic_step(world, min(quiet_s, now_s - world.now_s))
        else:
            _physics_step(world)


def _quiet_s(world: PhysicsWorld) -> float:
    """How long the robot may move kinematically now (0: MuJoCo must step).

    Only while no book is awake or held and no geom of the robot reports anything
    within its margin: then `QUIET_STEP_S` with the fingers far from every shelf and
    every book on a shelf, else `CLEAR_STEP_S` (no robot point moves past its margin).
    """
    awake = world.data.body_awake[world._book_ids]
    if np.any(awake == int(mujoco.mjtSleepState.mjS_AWAKE)) or world.held_ids():
        return 0.0
    if not _robot_clear(world):
        return 0.0
    if world._fallen:
        return CLEAR_STEP_S
    return QUIET_STEP_S if world.far_from_shelves(_tips_now(world)) else CLEAR_STEP_S


def _tips_now(world: PhysicsWorld) -> FloatArray:
    """The middle between the fingertips from the model's own kinematics (cheap)."""
    d = world.data
    length = world.hand_model.geometry.length_m
    tips = [d.xpos[b] + length * d.xmat[b].reshape(3, 3)[:, 0] for b in (world._left, world._right)]
    out: FloatArray = 0.5 * (tips[0] + tips[1])
    return out


def _robot_clear(world: PhysicsWorld) -> bool:
    """Whether no geom of the robot has anything within `CLEARANCE_M` now (MuJoCo's
    collision run with that margin on the robot's geoms; not again for
    `RECHECK_STEPS` steps after it found something)."""
    if world.steps < world._recheck_at:
        return False
    m, d = world.model, world.data
    m.geom_margin[world._robot_geom] = CLEARANCE_M
    mujoco.mj_kinematics(m, d)
    mujoco.mj_collision(m, d)
    m.geom_margin[world._robot_geom] = 0.0
    world._contacts = None
    n = int(d.ncon)
    near = n > 0 and bool(np.any(world._robot_geom[np.asarray(d.contact.geom[:n])]))
    if near:
        world._recheck_at = world.steps + RECHECK_STEPS
    return not near


def _physics_step(world: PhysicsWorld) -> None:
    dt = TIMESTEP_S
    t = world.now_s + dt
    d = world.data
    world.base.step(dt)
    world._set_base(world.base.true_pose, *world.base.velocity())
    pose = world.base.true_pose
    d.ctrl[world._arm_act] = world.arm.command(t, dt, (pose.x, pose.y, pose.yaw))
    goal_m, force_n = world.gripper.command(dt)
    force_n = world.faults.finger_force_n(force_n)
    d.ctrl[world._finger_act] = 0.5 * goal_m
    world.model.actuator_forcerange[world._finger_act] = (-force_n, force_n)
    mujoco.mj_step(world.model, d)
    world.steps += 1
    world.now_s = t
    world._hand = None
    world._contacts = None
    reason = world.arm.observe(t, dt, d.actuator_force[world._arm_act])
    if reason:
        world.log(t, f"arm: {reason}")
    world.gripper.observe(dt)
    world.remember_camera(world.hand()["camera"])
    if world.steps % SYNC_EVERY == 0:
        world._sync()  # the books' places, and their changes logged, every few steps
        world.faults.after_step()


def _kinematic_step(world: PhysicsWorld, dt: float) -> None:
    """Nothing to touch: the base and the joints follow their goals exactly."""
    t = world.now_s + dt
    d = world.data
    world.base.step(dt)
    world._set_base(world.base.true_pose)
    pose = world.base.true_pose
    q = world.arm.command(t, dt, (pose.x, pose.y, pose.yaw))
    d.qvel[world._arm_v] = (q - d.qpos[world._arm_q]) / dt
    d.qpos[world._arm_q] = q
    d.ctrl[world._arm_act] = q
    goal_m, _ = world.gripper.command(dt)
    d.qvel[world._finger_v] = (0.5 * goal_m - d.qpos[world._finger_q]) / dt
    d.qpos[world._finger_q] = 0.5 * goal_m
    d.ctrl[world._finger_act] = 0.5 * goal_m
    d.time = t
    world.now_s = t
    world._hand = None
    world._contacts = None
    world.arm.observe(t, dt, np.zeros(len(world._arm_act)))
    world.gripper.observe(dt)
    world.remember_camera(world.hand()["camera"])


def settle_shelves(world: PhysicsWorld) -> float:
    """Let the generated shelves come to rest before time 0; returns how long it took."""
    m, d = world.model, world.data
    awake = int(mujoco.mjtSleepState.mjS_AWAKE)
    m.opt.timestep = SETTLE_STEP_S  # coarser: only resting books move
    steps = round(SETTLE_S / SETTLE_STEP_S)
    k = 0
    for k in range(1, steps + 1):
        mujoco.mj_step(m, d)
        if k % 25 == 0 and not np.any(d.body_awake[world._book_ids] == awake):
            break
    m.opt.timestep = TIMESTEP_S
    d.time = 0.0
    world._contacts = None
    world._sync(force=True)
    for book in world.books.values():
        before = world.generated[book.id]
        moved = float(np.linalg.norm(book.T_shelf_book[:3, 3] - before[:3, 3]))
        tipped = abs(lean_of(book.T_shelf_book) - lean_of(before))
        if moved > SETTLE_MOVED_M or tipped > SETTLE_TIP_RAD:
            world.log(
                0.0,
                f"settling: {book.id} moved {moved * 1e3:.1f} mm, lean"
                f" {math.degrees(lean_of(before)):.1f} -> "
                f"{math.degrees(lean_of(book.T_shelf_book)):.1f} deg",
            )
    return k * SETTLE_STEP_S
