"""Random shelves for tests and benchmarks, and the camera pose of a scan.

Books A5 to A4 (210 to 297 mm tall), 12 to 50 mm thick, gaps of 0 to 40 mm, spine depths
varying by a centimetre, some leaning up to 25 degrees against their left or right
neighbour, each with a title. Seeded: the same generator state gives the same shelf.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.scene import (
    BookBox,
    ShelfScene,
    book_pose,
    rot_x,
    rot_y,
    rot_z,
    translation,
)

FloatArray = NDArray[np.float64]

#: (height, depth) of standing books, m: A5, B5, A4 and in between.
SIZES_M = ((0.210, 0.148), (0.235, 0.165), (0.257, 0.182), (0.297, 0.210))


def _section(book: BookBox) -> FloatArray:
    """The book's outline in the shelf's y-z plane (4 corners)."""
    c = book.corners()
    pts: FloatArray = c[[0, 1, 3, 2], 1:]  # x = 0 face: (-t/2,0), (-t/2,h), (t/2,h), (t/2,0)
    return pts


def _interval(poly: FloatArray, z: float) -> tuple[float, float] | None:
    """y-interval of a convex polygon (y, z) on the line at height z."""
    ys = []
    for i in range(len(poly)):
        (y0, z0), (y1, z1) = poly[i], poly[(i + 1) % len(poly)]
        if (z0 - z) * (z1 - z) <= 0 and z0 != z1:
            ys.append(y0 + (z - z0) / (z1 - z0) * (y1 - y0))
    return (min(ys), max(ys)) if ys else None


def _clearance(prev: FloatArray, new: FloatArray) -> float:
    """How far ``new`` can move toward +y before it meets ``prev`` (to its left)."""
    top = min(prev[:, 1].max(), new[:, 1].max())
    best = math.inf
    for z in np.linspace(1e-4, top - 1e-4, 16):
        a, b = _interval(prev, float(z)), _interval(new, float(z))
        if a is not None and b is not None:
            best = min(best, a[0] - b[1])
    return best


def random_gap_m(rng: np.random.Generator) -> float:
    """A gap between neighbours: touching, narrow (2-5 mm, one boundary) or open."""
    kind = rng.uniform()
    if kind < 0.35:
        return float(rng.uniform(0.0, 0.0005))
    if kind < 0.5:
        return float(rng.uniform(0.0005, 2e-3))
    if kind < 0.75:
        return float(rng.uniform(2e-3, 5e-3))
    return float(rng.uniform(5e-3, 0.04))


def random_shelf(
    rng: np.random.Generator,
    *,
    shelf_length_m: float = 0.9,
    lean_probability: float = 0.2,
    max_lean_rad: float = math.radians(25.0),
    start_y_m: float | None = None,
) -> ShelfScene:
    """A board filled from its left end (+y) to its right end with random books."""
    half = shelf_length_m / 2
    y = half - 0.01 if start_y_m is None else start_y_m
    books: list[BookBox] = []
    prev: FloatArray | None = None
    while True:
        t = float(rng.uniform(0.012, 0.050))
        h, depth = SIZES_M[int(rng.integers(len(SIZES_M)))]
        h += float(rng.uniform(-0.005, 0.005))
        lean = 0.0
        if rng.uniform() < lean_probability:
            lean = float(rng.choice([-1.0, 1.0]) * rng.uniform(math.radians(3), max_lean_rad))
        x_s = float(rng.uniform(-0.005, 0.005))
        albedo = float(np.clip(rng.normal(0.39, 0.06), 0.25, 0.6))
        seed = int(rng.integers(1 << 30))
        radius = float(rng.uniform(0.002, 0.004))
        gap = random_gap_m(rng)
        trial = BookBox(book_pose(x_s, 0.0, lean, t), t, h, depth, radius, albedo, seed)
        section = _section(trial)
        shift = y - section[:, 0].max() if prev is None else _clearance(prev, section) - gap
        book = trial.moved(translation(0.0, shift, 0.0) @ trial.T_shelf_book)
        section = _section(book)
        if section[:, 0].min() < -half + 0.005:
            break
        books.append(book)
        prev = section
    return ShelfScene(tuple(books), shelf_length_m=shelf_length_m)


def scan_pose(
    y_m: float,
    *,
    distance_m: float = 0.25,
    laser_height_m: float = 0.09,
    rng: np.random.Generator | None = None,
    waver_m: float = 0.003,
    waver_rad: float = math.radians(1.5),
    tilt_deg: float = 20.0,
    baseline_m: float = 0.10,
) -> FloatArray:
    """T_shelf_camera of a scan: C parallel to S, ``distance_m`` in front of the spines.

    The camera's height puts the laser line ``laser_height_m`` above the board on the
    spines; with ``rng`` the pose wavers by up to ``waver_m`` and ``waver_rad``.
    """
    z = laser_height_m + baseline_m - distance_m * math.tan(math.radians(tilt_deg))
    T = translation(-distance_m, y_m, z)
    if rng is not None:
        dx, dy, dz = rng.uniform(-waver_m, waver_m, 3)
        rx, ry, rz = rng.uniform(-waver_rad, waver_rad, 3)
        T = translation(dx, dy, dz) @ T @ rot_z(rz) @ rot_y(ry) @ rot_x(rx)
    return T
