"""Small rigid-body helpers of the simulation: 4 x 4 transforms and book cross-sections."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def transform(
    R: FloatArray | None = None, t: tuple[float, float, float] | FloatArray = (0, 0, 0)
) -> FloatArray:
    """A 4 x 4 transform from a rotation (identity when None) and a translation."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = t
    return T


def rot_x(angle: float) -> FloatArray:
    """3 x 3 rotation by ``angle`` rad about x."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(angle: float) -> FloatArray:
    """3 x 3 rotation by ``angle`` rad about z."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def invert(T: FloatArray) -> FloatArray:
    """The inverse of a rigid 4 x 4 transform."""
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def frozen(array: FloatArray) -> FloatArray:
    """A read-only copy."""
    out = np.array(array, dtype=np.float64)
    out.setflags(write=False)
    return out


def book_pose(spine_x_m: float, pivot_y_m: float, lean: float, thickness_m: float) -> FloatArray:
    """T_shelf_book of a book standing on the board and resting on one bottom corner.

    The book frame B (docs/frames.md, the renderer's BookBox) has its origin at the middle of
    the bottom edge of the spine face. A book leaning by ``lean`` (> 0: top toward +y) rests
    on its bottom +y corner, a book leaning the other way on its -y corner; that corner is
    at y = ``pivot_y_m`` on the board (for lean 0 the +y corner).
    """
    half = thickness_m / 2.0
    R = rot_x(-lean)
    corner_b = np.array([0.0, half if lean >= 0 else -half, 0.0])
    origin = np.array([spine_x_m, pivot_y_m, 0.0]) - R @ corner_b
    return transform(R, origin)


def lean_of(T_shelf_book: FloatArray) -> float:
    """The lean (rad) of a book pose, positive with the top toward +y."""
    z_axis = T_shelf_book[:3, 2]
    return math.atan2(float(z_axis[1]), float(z_axis[2]))


def section(T_shelf_book: FloatArray, thickness_m: float, height_m: float) -> FloatArray:
    """The book's cross-section in the shelf's y-z plane: 4 corners (y, z), shape (4, 2)."""
    half = thickness_m / 2.0
    local = np.array(
        [[0.0, -half, 0.0], [0.0, half, 0.0], [0.0, half, height_m], [0.0, -half, height_m]]
    )
    points = local @ T_shelf_book[:3, :3].T + T_shelf_book[:3, 3]
    out: FloatArray = points[:, 1:3]
    return out


def extent_at(polygon: FloatArray, z_m: FloatArray) -> tuple[FloatArray, FloatArray]:
    """For each height, the (min y, max y) of a convex polygon; NaN where it is absent."""
    z = np.asarray(z_m, dtype=np.float64)
    low = np.full(z.shape, np.inf)
    high = np.full(z.shape, -np.inf)
    for k in range(len(polygon)):
        (y0, z0), (y1, z1) = polygon[k], polygon[(k + 1) % len(polygon)]
        zmin, zmax = min(z0, z1), max(z0, z1)
        inside = (z >= zmin) & (z <= zmax)
        if zmax - zmin < 1e-12:
            ys_lo = np.full(z.shape, min(y0, y1))
            ys_hi = np.full(z.shape, max(y0, y1))
        else:
            f = (z - z0) / (z1 - z0)
            ys_lo = ys_hi = y0 + f * (y1 - y0)
        low = np.where(inside, np.minimum(low, ys_lo), low)
        high = np.where(inside, np.maximum(high, ys_hi), high)
    missing = ~np.isfinite(low)
    low[missing] = np.nan
    high[missing] = np.nan
    return low, high
