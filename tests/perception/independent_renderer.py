"""A second, deliberately different renderer of the sensor, to check perception is not
tuned to the package's own (`bookbot_bt.perception.render`).

Built to SENSOR.md only: the camera frame C (x forward, y left, z up), the camera
matrix and distortion of the sensor (its per-pixel rays), the laser plane ``n . X = d``.
Everything else differs from the package renderer on purpose:

- geometry: an analytic z-buffer in C; every spine is a flat face at its own depth, the
  books' sections in the y-z plane are rotated rectangles (leaning books), their edges
  rounded prisms: the face recedes by ``r - sqrt(r^2 - (r - e)^2)`` within ``r`` of an edge
  (e: distance to it), found by one fixed-point step instead of an exact intersection;
- shading: a headlight model, ``albedo * (0.25 + 0.75 cos^1.5)`` of the angle between the
  normal and the ray, a vertical light gradient, no shadows of the room light;
- stripe: a Lorentzian-squared profile across the laser plane (not a Gaussian), lit by
  the cosine toward the projector, with shadows only from nearer spines;
- titles: dark or light blocks of letters' size in the spine's middle third; books of
  any grey;
- camera: a 3 x 3 box blur, then Poisson-like shot noise and uniform read noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.render import BookTruth

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Spine:
    """A book in C: its spine face at depth ``x_m``; its section's bottom middle at
    (``y_m``, ``z0_m``); thickness, height, lean (rad, top toward +y), edge radius,
    albedo and title blocks (u0, u1, v0, v1, factor) in the book's own coordinates."""

    x_m: float
    y_m: float
    z0_m: float
    thickness_m: float
    height_m: float
    lean: float
    radius_m: float
    albedo: float
    blocks: tuple[tuple[float, float, float, float, float], ...]

    def local(self, y: FloatArray, z: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(u, v): across the thickness (left positive) and along the height."""
        c, s = math.cos(self.lean), math.sin(self.lean)
        dy, dz = y - self.y_m, z - self.z0_m
        # the book's axis (up) is (s, c) in (y, z); across is (c, -s)
        return dy * c - dz * s, dy * s + dz * c


def random_spines(rng: np.random.Generator, laser_z_m: float) -> list[Spine]:
    """A row of 8 to 14 books across the view, some flush, some leaning, some apart."""
    out: list[Spine] = []
    y = 0.16
    x_front = 0.25
    board_z = laser_z_m - 0.09
    while y > -0.16:
        t = float(rng.uniform(0.008, 0.06))
        h = float(rng.uniform(0.20, 0.30))
        lean = float(rng.choice([0.0, 0.0, 0.0, rng.uniform(-0.3, 0.3)]))
        flush = rng.uniform() < 0.4
        gap = 0.0 if flush else float(rng.uniform(0.0, 0.008))
        x = x_front + (0.0 if flush else float(rng.uniform(-0.004, 0.004)))
        r = float(rng.choice([0.0, rng.uniform(0.0005, 0.0015), rng.uniform(0.002, 0.005)]))
        r = min(r, t / 3)
        # the y-extent of the leaning rectangle over its height
        c, s = math.cos(lean), math.sin(lean)
        left_extent = max(t / 2 * c, t / 2 * c + h * s)
        right_extent = max(t / 2 * c, t / 2 * c - h * s)
        y_c = y - gap - left_extent
        blocks = []
        for _ in range(int(rng.integers(3, 9))):
            v0 = float(rng.uniform(0.12, 0.7)) * h
            blocks.append(
                (
                    float(rng.uniform(-0.2, 0.0)) * t,
                    float(rng.uniform(0.0, 0.2)) * t,
                    v0,
                    v0 + float(rng.uniform(0.005, 0.02)),
                    float(rng.choice([0.4, 1.6])),
                )
            )
        out.append(
            Spine(x, y_c, board_z, t, h, lean, r, float(rng.uniform(0.15, 0.6)), tuple(blocks))
        )
        y = y_c - right_extent
    return out


def _surface(
    spine: Spine, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_]]:
    """Depth, in-section normal components (n_x, n_u) and the inside mask of rays
    (1, a, b) on one spine, with the rounded edges' recess."""
    x = np.full(a.shape, spine.x_m)
    for _ in range(2):  # fixed-point step onto the recessed surface
        u, v = spine.local(x * a, x * b)
        e = spine.thickness_m / 2 - np.abs(u)  # distance to the nearer edge
        r = spine.radius_m
        inside = (e >= 0) & (v >= 0) & (v <= spine.height_m)
        if r > 0:
            k = np.clip(r - e, 0.0, r)
            recess = r - np.sqrt(np.maximum(r * r - k * k, 0.0))
        else:
            k = np.zeros_like(e)
            recess = np.zeros_like(e)
        x = spine.x_m + np.where(inside, recess, 0.0)
    sin_phi = np.clip(k / r, 0.0, 1.0) if r > 0 else np.zeros_like(e)
    n_x: FloatArray = -np.sqrt(1.0 - sin_phi**2)
    n_u: FloatArray = np.sign(u) * sin_phi
    return np.asarray(x, np.float64), n_x, n_u, np.asarray(inside, bool)


def render(
    spines: list[Spine], sensor: SensorModel, rng: np.random.Generator, *, wall_m: float = 0.45
) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
    """Laser-on and laser-off frames of the spines, seen from C."""
    a, b = (np.asarray(v, np.float64) for v in sensor.pixel_rays())
    depth = np.full(a.shape, wall_m)
    albedo = np.full(a.shape, 0.12)
    cos_view = np.full(a.shape, 1.0)
    normal = np.zeros((*a.shape, 3))
    normal[..., 0] = -1.0
    owner = np.full(a.shape, -1)
    for i, spine in enumerate(spines):
        x, n_x, n_u, inside = _surface(spine, a, b)
        nearer = inside & (x < depth)
        u, v = spine.local(x * a, x * b)
        tex = np.ones(a.shape)
        for u0, u1, v0, v1, f in spine.blocks:
            tex = np.where((u >= u0) & (u <= u1) & (v >= v0) & (v <= v1), f, tex)
        c, s = math.cos(spine.lean), math.sin(spine.lean)
        depth = np.where(nearer, x, depth)
        albedo = np.where(nearer, spine.albedo * tex, albedo)
        normal[..., 0] = np.where(nearer, n_x, normal[..., 0])
        normal[..., 1] = np.where(nearer, n_u * c, normal[..., 1])
        normal[..., 2] = np.where(nearer, -n_u * s, normal[..., 2])
        owner = np.where(nearer, i, owner)
    ray = np.stack([np.ones_like(a), a, b], axis=-1)
    ray /= np.linalg.norm(ray, axis=-1, keepdims=True)
    cos_view = np.clip(-(normal * ray).sum(axis=-1), 0.0, 1.0)
    rows = np.linspace(1.15, 0.85, a.shape[0])[:, None]
    plain = 235.0 * albedo * (0.25 + 0.75 * cos_view**1.5) * rows
    # the laser: distance of the surface point to the plane, a Lorentzian-squared profile
    points = ray / ray[..., :1] * depth[..., None]
    dist = points @ sensor.laser_normal - sensor.laser_offset_m
    half = 0.0007
    profile = 1.0 / (1.0 + (dist / half) ** 2) ** 2
    to_proj = sensor.projector_origin - points
    to_proj /= np.linalg.norm(to_proj, axis=-1, keepdims=True)
    cos_in = np.clip((normal * to_proj).sum(axis=-1), 0.0, 1.0)
    laser = plain + 520.0 * albedo * cos_in * profile
    # shadows: a point behind a nearer spine on the way to the projector gets no laser
    for i, spine in enumerate(spines):
        others = owner != i
        lit_rows = others & (profile > 0.01)
        if not lit_rows.any():
            continue
        p = points[lit_rows]
        q = sensor.projector_origin
        t_face = (spine.x_m - q[0]) / np.maximum(p[:, 0] - q[0], 1e-9)
        hit = q + t_face[:, None] * (p - q)
        u, v = spine.local(hit[:, 1], hit[:, 2])
        blocked = (t_face > 0) & (t_face < 0.999) & (np.abs(u) < spine.thickness_m / 2)
        blocked &= (v >= 0) & (v <= spine.height_m)
        idx = np.nonzero(lit_rows)
        laser[idx[0][blocked], idx[1][blocked]] = plain[idx[0][blocked], idx[1][blocked]]
    frames = []
    for image in (laser, plain):
        blurred = cv2.blur(image.astype(np.float32), (3, 3))
        shot = rng.poisson(np.clip(blurred, 0, 400) * 2.0) / 2.0
        noisy = shot + rng.uniform(-1.5, 1.5, image.shape)
        frames.append(np.clip(noisy + 0.5, 0, 255).astype(np.uint8))
    return frames[0], frames[1]


def truths(spines: list[Spine], sensor: SensorModel) -> list[BookTruth]:
    """The true pose-features of the spines whose middle at the laser line is in view and
    not hidden, left to right (the same definition as SENSOR.md's)."""
    n, d = sensor.laser_normal, sensor.laser_offset_m
    out = []
    for i, spine in enumerate(spines):
        c, s = math.cos(spine.lean), math.sin(spine.lean)
        # the laser line on the face plane x = x_m: n_x x + n_y y + n_z z = d (n_y ~ 0)
        z_line = (d - n[0] * spine.x_m) / n[2]
        crossings = []
        for u in (spine.thickness_m / 2, 0.0, -spine.thickness_m / 2):
            # points (y, z) = (y_m + u c + v s, z0 + v c - u s) with z = z_line
            v = (z_line - spine.z0_m + u * s) / c
            crossings.append((spine.y_m + u * c + v * s, v))
        if not all(0 < v < spine.height_m for _, v in crossings):
            continue
        pts = np.array([[spine.x_m, y, z_line] for y, _ in crossings])
        pix = sensor.project(pts)
        margin = 4.0
        inside = [
            margin <= cc <= sensor.width - 1 - margin and margin <= rr <= sensor.height - 1 - margin
            for cc, rr in pix
        ]
        if not inside[1]:
            continue
        hidden = [
            any(
                o.x_m < spine.x_m - 1e-4
                and abs(o.local(p[1] * o.x_m / p[0], p[2] * o.x_m / p[0])[0]) < o.thickness_m / 2
                for o in spines
            )
            for p in pts
        ]
        if hidden[1]:
            continue
        out.append(
            BookTruth(
                index=i,
                y_left=float(pts[0, 1]),
                y_right=float(pts[2, 1]),
                spine_x=spine.x_m,
                lean=spine.lean,
                thickness=spine.thickness_m,
                col_left=float(pix[0, 0]),
                col_right=float(pix[2, 0]),
                row=float(pix[1, 1]),
                left_visible=not hidden[0],
                right_visible=not hidden[2],
                partial=not (inside[0] and inside[2]),
            )
        )
    out.sort(key=lambda t: -t.y_left)
    return out
