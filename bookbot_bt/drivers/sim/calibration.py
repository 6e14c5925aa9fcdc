"""Calibration errors of the simulated robot: where things really are, not where the
robot's description and map say (``camera_offset_mm``, ``camera_rot_deg``,
``shelf_offset_mm``; joint offsets are drawn in the world).

Each error is drawn once per world from the seed: a direction uniform on the sphere
(or in the floor plane) and a size uniform up to the setting. The robot is given the
nominal description and map; the world uses the true ones.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.geometry import FloatArray
from bookbot_bt.library import LibraryMap


def _direction(rng: np.random.Generator) -> FloatArray:
    v = rng.standard_normal(3)
    out: FloatArray = v / max(float(np.linalg.norm(v)), 1e-12)
    return out


def camera_error(offset_m: float, rotation_rad: float, rng: np.random.Generator) -> FloatArray:
    """The camera's true pose in its nominal frame: a 4 x 4 (identity for no error)."""
    shift = offset_m * float(rng.uniform(0.0, 1.0)) * _direction(rng)
    turn = rotation_rad * float(rng.uniform(0.0, 1.0)) * _direction(rng)
    T = np.eye(4)
    T[:3, :3] = pin.exp3(turn)
    T[:3, 3] = shift
    return T


def offset_library(library: LibraryMap, offset_m: float, rng: np.random.Generator) -> LibraryMap:
    """The library as it really stands: each shelf up to ``offset_m`` off its mapped pose
    along x and y, and turned so that its ends move by up to half that more."""
    if offset_m <= 0.0:
        return library
    shelves = {}
    for shelf_id, shelf in library.shelves.items():
        dx, dy = (offset_m * float(rng.uniform(-1.0, 1.0)) for _ in range(2))
        dyaw = 0.5 * offset_m / (shelf.length_m / 2.0) * float(rng.uniform(-1.0, 1.0))
        pose = shelf.pose
        true = Pose2D(
            pose.x + dx,
            pose.y + dy,
            math.atan2(math.sin(pose.yaw + dyaw), math.cos(pose.yaw + dyaw)),
        )
        shelves[shelf_id] = dataclasses.replace(shelf, pose=true)
    return dataclasses.replace(library, shelves=shelves)
