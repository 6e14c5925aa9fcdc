"""Fingers against books: the rules by which a finger plate pushes a book it meets.

Each finger is a plate of real thickness (the robot description's finger geometry),
sampled on both faces. At every step, every sample that lies inside a book of the board the
hand works at is a contact, and the world makes the book give way by the smallest of
these, in this order (docs/simulation.md, "Grasping by geometry"):

1. **Wedge in.** If moving the book sideways (along the shelf's y, away from the finger) by
   at most ``wedge_m`` clears the plate, the finger slides into the gap and pushes the book
   aside; a book it bumps into is pushed along in turn (a chain), up to the side panels.
2. **Tilt.** Otherwise, if the plate sits no more than ``tilt_m`` inside the book's side,
   the finger rides down the book's rounded top edge and tips it away from itself, about
   its far bottom edge, by the smallest angle that clears the plate.
3. **Push back.** Otherwise the finger has landed on the book's top: pressed and dragged,
   the book slides back into the shelf (along x) until it clears the plate.
4. **Stall.** If the back wall, a side panel or a lean past 30 degrees stops all three,
   the finger stalls on the book and the arm's motion is blocked.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, extent_at, invert, lean_of, rot_x, transform

#: Sample spacing over a plate's length and width, m.
PLATE_STEP_M = 0.005
#: Heights compared when books push books, m.
_LEVELS = np.arange(0.0, 0.45, 0.002)
#: The largest lean a pushed book may reach before it counts as stalled.
MAX_LEAN = math.radians(30.0)
#: Extra distance a pushed book is moved beyond bare clearance, m.
CLEAR_M = 0.0003


@dataclass(frozen=True)
class PlateSamples:
    """Sample points of one finger plate, in the shelf frame.

    Attributes:
        name: "finger_left" or "finger_right".
        points: (N, 3) points on both faces of the plate.
        inner: (M, 3) points on the inner face (toward the other finger), a finer grid.
        inward: unit vector from this plate toward the other, shelf frame.
        cell_m2: area each inner sample stands for.
    """

    name: str
    points: FloatArray
    inner: FloatArray
    inward: FloatArray
    cell_m2: float


@functools.lru_cache(maxsize=16)
def _grid(length_m: float, width_m: float, step_m: float, faces: tuple[float, ...]) -> FloatArray:
    """Sample points of a plate's faces in its own frame (length x, width y, faces at z)."""
    nx = max(2, round(length_m / step_m) + 1)
    ny = max(2, round(width_m / step_m) + 1)
    xs = np.linspace(-length_m / 2, length_m / 2, nx)
    ys = np.linspace(-width_m / 2, width_m / 2, ny)
    gx, gy = (a.ravel() for a in np.meshgrid(xs, ys, indexing="ij"))
    out = np.concatenate([np.stack([gx, gy, np.full(gx.shape, z)], axis=1) for z in faces])
    out.setflags(write=False)
    return out


def plate_samples(
    name: str,
    T_shelf_plate: FloatArray,
    length_m: float,
    width_m: float,
    thickness_m: float,
    inward_sign: float,
    inner_step_m: float | None = None,
) -> PlateSamples:
    """Samples of a plate box centred at ``T_shelf_plate`` (length x, width y, thickness z).

    ``inward_sign`` is +1 when the other finger lies toward the plate's +z. The inner-face
    grid (for closing on books) is built only when ``inner_step_m`` is given.
    """

    R, t = T_shelf_plate[:3, :3], T_shelf_plate[:3, 3]
    both_faces = _grid(length_m, width_m, PLATE_STEP_M, (-thickness_m / 2, thickness_m / 2))
    points = both_faces @ R.T + t
    inward = R[:, 2] * inward_sign
    if inner_step_m is None:
        return PlateSamples(name, points, np.zeros((0, 3)), inward, 0.0)
    face = _grid(length_m, width_m, inner_step_m, (inward_sign * thickness_m / 2,))
    inner = face @ R.T + t
    return PlateSamples(name, points, inner, inward, inner_step_m * inner_step_m)


def inside(book: SimBook, points: FloatArray, margin_m: float = 0.0) -> FloatArray:
    """The points (N, 3, shelf frame) inside a book's box, in the book's frame: (K, 3)."""
    T = invert(book.T_shelf_book)
    local = points @ T[:3, :3].T + T[:3, 3]
    half = book.thickness_m / 2 - margin_m
    mask = (
        (local[:, 0] > margin_m)
        & (local[:, 0] < book.depth_m - margin_m)
        & (np.abs(local[:, 1]) < half)
        & (local[:, 2] > margin_m)
        & (local[:, 2] < book.height_m - margin_m)
    )
    out: FloatArray = local[mask]
    return out


@dataclass(frozen=True)
class Push:
    """How a book gives way to a plate: kind and amount."""

    kind: str  # "aside", "tilt", "back" or "stall"
    amount: float  # m along y (signed), rad of lean (signed) or m along x
    reason: str = ""


def choose_push(
    book: SimBook, local: FloatArray, *, wedge_m: float, tilt_m: float, shelf_depth_m: float
) -> Push:
    """The rule that applies to a book with plate samples ``local`` (its frame) inside it."""
    half = book.thickness_m / 2
    to_left = float(np.max(half - local[:, 1]))  # book moves -y (right) by this to clear...
    to_right = float(np.max(local[:, 1] + half))  # ...or +y (left) by this
    # a book pushed from its left side (samples near +y face) moves right (-y)
    if to_left <= to_right:
        depth, direction = to_left, -1.0
    else:
        depth, direction = to_right, 1.0
    if depth <= wedge_m:
        return Push("aside", direction * (depth + CLEAR_M))
    if depth <= tilt_m:
        # tip about the far bottom edge: points at height z move sideways by ~ z * angle
        heights = np.maximum(local[:, 2], 0.02)
        angle = float(np.max((depth + CLEAR_M) / heights))
        # moving the top toward +y is a positive lean
        return Push("tilt", direction * angle)
    back = float(np.max(local[:, 0])) + CLEAR_M
    if book.spine_x_m + back + book.depth_m > shelf_depth_m:
        return Push("stall", 0.0, f"finger stalled on book {book.id} (against the back wall)")
    return Push("back", back)


def about_corner(T: FloatArray, half_m: float, angle: float, side: float) -> FloatArray:
    """``T`` turned by ``angle`` more lean about its bottom edge on ``side`` (+1: +y)."""
    corner = T @ np.array([0.0, side * half_m, 0.0, 1.0])
    R = rot_x(-(lean_of(T) + angle))
    origin = corner[:3] - R @ np.array([0.0, side * half_m, 0.0])
    origin[2] = max(origin[2], 0.0)
    return transform(R, origin)


def tilted(book: SimBook, angle: float) -> FloatArray:
    """The book's pose with ``angle`` more lean, turned about the bottom edge it rests on.

    A leaning book rests on the edge on its leaning side and turns about it, back to
    upright if need be; an upright book (or one turned past upright) turns about the edge
    on the side its top moves toward.
    """
    T = book.T_shelf_book
    half = book.thickness_m / 2
    lean = lean_of(T)
    target = lean + angle
    if abs(lean) > 1e-12 and (target == 0.0 or np.sign(target) != np.sign(lean)):
        upright = about_corner(T, half, -lean, float(np.sign(lean)))
        if abs(target) < 1e-12:
            return upright
        return about_corner(upright, half, target, float(np.sign(target)))
    side = float(np.sign(lean)) if abs(lean) > 1e-12 else (1.0 if angle >= 0 else -1.0)
    return about_corner(T, half, angle, side)


def overlap_y(pusher: SimBook, other: SimBook, direction: float) -> float:
    """How far ``other`` must move along ``direction`` (+-1 in y) to clear ``pusher``."""
    x0, x1 = pusher.spine_x_m, pusher.spine_x_m + pusher.depth_m
    if other.spine_x_m >= x1 or other.spine_x_m + other.depth_m <= x0:
        return 0.0
    p_low, p_high = extent_at(pusher.section(), _LEVELS)
    o_low, o_high = extent_at(other.section(), _LEVELS)
    both = np.isfinite(p_low) & np.isfinite(o_low)
    if not np.any(both):
        return 0.0
    # pusher moving right (-y): the other's left side must go below the pusher's right side
    need = o_high[both] - p_low[both] if direction < 0 else p_high[both] - o_low[both]
    if float(np.max(need)) <= 0.0:
        return 0.0
    return max(0.0, float(np.max(need)) + 1e-5)
