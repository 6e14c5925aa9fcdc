"""The physics world's model: the library map, its books and the robot, as one MuJoCo spec.

`build_spec` starts from the project's URDF (the model Pinocchio uses, parsed by MuJoCo's
own URDF importer) and adds the library to it:

- the robot: the base keeps its three planar joints, made so heavy (`BASE_ARMATURE`) that
  nothing the arm touches moves it; the world sets their positions and velocities from the
  base's controller each step (kinematic, but with velocities, so a held book's friction
  feels the base's motion: a mocap body would teleport and drag nothing). The arm's six
  joints get position servos with the URDF's effort limits, a stiffness that saturates at
  `SATURATION_ERROR_RAD`, reflected rotor inertia and gravity compensation (the servos'
  integral action); each finger slide gets a position servo limited to the gripper's
  force. The robot's geoms collide with the world and the books, not with each other.
- each shelf: its boards, two side panels, a back and a top, as static wooden boxes.
- each book: a free body of its real mass with the inertia of a uniform box, its box
  shape with a rounded spine (two vertical cylinders of the book's edge radius at the
  spine's corners, where the radius leaves a flat between them), paper friction. The
  rounded spine meets only the robot: between books and against the wood the box alone
  counts (its first ``r`` of depth, the rounded corners, hardly ever touches anything).
- the floor.

`spec.to_xml()` gives the MJCF (for inspection in MuJoCo's viewer, and the tests).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray
from bookbot_bt.drivers.sim.physics import materials as mat
from bookbot_bt.library import LibraryMap, Shelf

#: The arm's joints and the fingers, as the robot description names them.
ARM_JOINTS = ("j1", "j2", "j3", "j4", "j5", "j6")
FINGER_JOINTS = ("finger_left", "finger_right")
BASE_JOINTS = ("base_x", "base_y", "base_yaw")
#: Reflected inertia of the base's planar joints (kg, kg m^2): the base is moved kinematically.
BASE_ARMATURE = 1e5
#: Joints of the wrist, with the smaller servos.
WRIST_JOINTS = ("j4", "j5", "j6")
#: The smallest rounded-spine radius worth modelling, m.
MIN_EDGE_RADIUS_M = 0.001


@dataclass(frozen=True)
class Frictions:
    """The friction coefficients of the world's pairs (the ``sim`` settings' values).

    Attributes:
        pad: finger pad on a cover (``friction``).
        paper: cover on cover (``paper_friction``).
        wood: cover on a board or panel, and on the floor (``board_friction``).
    """

    pad: float = 0.6
    paper: float = mat.PAPER_ON_PAPER
    wood: float = mat.PAPER_ON_WOOD


def book_body_name(book_id: str) -> str:
    """The MuJoCo body of a book."""
    return f"book:{book_id}"


def quat_of(R: FloatArray) -> FloatArray:
    """MuJoCo's (w, x, y, z) quaternion of a 3 x 3 rotation."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=np.float64).reshape(9))
    return q


def yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def build_spec(
    library: LibraryMap,
    books: Iterable[SimBook],
    urdf: str | Path,
    effort_limits: dict[str, float],
    frictions: Frictions,
) -> Any:
    """The whole world as a MuJoCo spec (not compiled).

    Args:
        library: the map: shelves, boards, board thickness.
        books: every book, at its generated pose (``T_world_book``).
        urdf: the robot description.
        effort_limits: each arm and finger joint's torque or force limit (N m, N).
        frictions: the coefficients of the pads, the covers and the wood.
    """
    spec = mujoco.MjSpec.from_file(str(urdf))
    spec.modelname = f"bookbot library {library.name}"
    _options(spec)
    _robot(spec, effort_limits, frictions.pad)
    world = spec.worldbody
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        friction=[frictions.wood, mat.TORSIONAL_M, mat.ROLLING_M],
        priority=mat.PRIORITY_WOOD,
        contype=mat.GROUP_WORLD,
        conaffinity=mat.GROUP_WORLD | mat.GROUP_ROBOT,
    )
    for shelf in library.shelves.values():
        # each shelf a static body of its own: its bounding box, not the whole library's,
        # is what the broad phase sets against the books
        body = world.add_body(name=f"shelf:{shelf.id}")
        _shelf(body, shelf, library.board_thickness_m, frictions.wood)
    for book in books:
        _book(world, book, frictions.paper)
    for geom in spec.geoms:
        geom.solref = [mat.CONTACT_TIMECONST_S, 1.0]
    return spec


def _options(spec: Any) -> None:
    option = spec.option
    option.timestep = mat.TIMESTEP_S
    option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    option.impratio = mat.IMPRATIO
    option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    option.sleep_tolerance = mat.SLEEP_TOLERANCE
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO
    spec.compiler.fusestatic = False  # keep the shelves' static bodies apart


def _robot(spec: Any, effort_limits: dict[str, float], pad_friction: float) -> None:
    """The URDF's robot made a kinematic base with a servoed arm and gripper."""
    for name in BASE_JOINTS:
        joint = spec.joint(name)
        joint.armature = BASE_ARMATURE
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    moving = False
    for body in spec.bodies:
        if body.name == "link1":
            moving = True
        for geom in body.geoms:
            geom.contype = mat.GROUP_ROBOT
            geom.conaffinity = 0
            finger = body.name.startswith("finger_")
            geom.density = mat.FINGER_DENSITY_KGPM3 if finger else mat.LINK_DENSITY_KGPM3
            if finger:
                geom.friction = [pad_friction, mat.TORSIONAL_M, mat.ROLLING_M]
                geom.priority = mat.PRIORITY_PAD
                geom.condim = 4
        if moving:
            body.gravcomp = 1.0
    for name in BASE_JOINTS:
        body = spec.joint(name).parent
        if not body.geoms:  # the URDF's massless links between the planar joints: a mass
            mass = body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0])
            mass.mass, mass.contype, mass.conaffinity, mass.group = 1.0, 0, 0, 3
    for name in ARM_JOINTS:
        joint = spec.joint(name)
        armature = mat.ARMATURE_SMALL_KGM2 if name in WRIST_JOINTS else mat.ARMATURE_LARGE_KGM2
        joint.armature = armature
        effort = effort_limits[name]
        kp = effort / mat.SATURATION_ERROR_RAD
        _servo(spec, name, kp, 2.0 * mat.DAMPING_RATIO * math.sqrt(kp * armature), effort)
    for name in FINGER_JOINTS:
        joint = spec.joint(name)
        joint.armature = mat.FINGER_ARMATURE_KG
        kv = 2.0 * mat.DAMPING_RATIO * math.sqrt(mat.FINGER_KP_NPM * mat.FINGER_ARMATURE_KG)
        _servo(spec, name, mat.FINGER_KP_NPM, kv, effort_limits[name])


def _servo(spec: Any, joint: str, kp: float, kv: float, limit: float) -> None:
    actuator = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    actuator.set_to_position(kp=kp, kv=kv)
    actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    actuator.forcerange = [-limit, limit]
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE


def _wood(
    world: Any, name: str, centre: FloatArray, half: FloatArray, yaw: float, friction: float
) -> None:
    world.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[float(h) for h in half],
        pos=[float(c) for c in centre],
        quat=yaw_quat(yaw),
        friction=[friction, mat.TORSIONAL_M, mat.ROLLING_M],
        priority=mat.PRIORITY_WOOD,
        contype=mat.GROUP_WORLD,
        conaffinity=mat.GROUP_WORLD | mat.GROUP_ROBOT,
        rgba=[0.55, 0.4, 0.25, 1.0],
    )


def _shelf(world: Any, shelf: Shelf, board_thickness_m: float, friction: float) -> None:
    """A shelf's boards, side panels, back and top, placed by its floor pose."""
    L, D, p = shelf.length_m, shelf.depth_m, mat.PANEL_M
    top = max(board.height_m + board.clearance_m for board in shelf.boards)
    T = shelf.T_world_shelf(0)
    yaw = shelf.pose.yaw

    def put(name: str, x: float, y: float, z: float, half: tuple[float, float, float]) -> None:
        centre = T[:3, :3] @ np.array([x, y, 0.0]) + np.array([T[0, 3], T[1, 3], z])
        _wood(world, f"{shelf.id}/{name}", centre, np.array(half), yaw, friction)

    for board in shelf.boards:
        z = board.height_m - board_thickness_m / 2
        put(f"board{board.index}", D / 2, 0.0, z, (D / 2, L / 2, board_thickness_m / 2))
    for side, sign in (("left", 1.0), ("right", -1.0)):
        put(f"panel_{side}", D / 2, sign * (L / 2 + p / 2), top / 2, (D / 2, p / 2, top / 2))
    put("back", D + p / 2, 0.0, top / 2, (p / 2, L / 2 + p, top / 2))
    put("top", D / 2, 0.0, top + p / 2, (D / 2 + p / 2, L / 2 + p, p / 2))


def _book(world: Any, book: SimBook, friction: float) -> None:
    """A book: a free body, box with a rounded spine, its mass, paper friction."""
    T = book.T_world_book
    body = world.add_body(
        name=book_body_name(book.id), pos=[float(v) for v in T[:3, 3]], quat=quat_of(T[:3, :3])
    )
    body.add_freejoint(name=f"{book.id}:free")
    d, t, h = book.depth_m, book.thickness_m, book.height_m
    body.explicitinertial = True
    body.mass = book.mass_kg
    body.ipos = [d / 2, 0.0, h / 2]
    m = book.mass_kg
    body.inertia = [m * (t * t + h * h) / 12, m * (d * d + h * h) / 12, m * (d * d + t * t) / 12]
    r = book.edge_radius_m
    rounded = MIN_EDGE_RADIUS_M <= r < t / 2 - 0.002
    paper = {
        "friction": [friction, mat.TORSIONAL_M, mat.ROLLING_M],
        "priority": mat.PRIORITY_PAPER,
        "contype": mat.GROUP_WORLD,
        "conaffinity": mat.GROUP_WORLD | mat.GROUP_ROBOT,
        "condim": 4,
        "rgba": [0.6, 0.55, 0.45, 1.0],
    }
    box, cylinder = mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER
    if not rounded:
        body.add_geom(name=f"{book.id}:box", type=box, size=[d / 2, t / 2, h / 2],
                      pos=[d / 2, 0.0, h / 2], **paper)  # fmt: skip
        return
    body.add_geom(name=f"{book.id}:box", type=box, size=[(d - r) / 2, t / 2, h / 2],
                  pos=[(d + r) / 2, 0.0, h / 2], **paper)  # fmt: skip
    # the rounded spine only meets the fingers (between books its r x r corners are nothing)
    spine = {**paper, "contype": mat.GROUP_SPINE, "conaffinity": mat.GROUP_ROBOT}
    body.add_geom(name=f"{book.id}:spine", type=box, size=[r / 2, t / 2 - r, h / 2],
                  pos=[r / 2, 0.0, h / 2], **spine)  # fmt: skip
    for side, sign in (("left", 1.0), ("right", -1.0)):
        edge = [r, sign * (t / 2 - r), h / 2]
        body.add_geom(name=f"{book.id}:edge_{side}", type=cylinder, size=[r, h / 2, 0.0],
                      pos=edge, **spine)  # fmt: skip
