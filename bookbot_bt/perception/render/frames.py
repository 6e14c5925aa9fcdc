"""`render_pair`: the laser-on and laser-off frames of a shelf scene, as the camera sees them."""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.raycast import (
    NOTHING,
    HitBuffer,
    cast_books,
    cast_fixed,
    occluded,
)
from bookbot_bt.perception.render.scene import ShelfScene
from bookbot_bt.perception.render.shading import (
    RenderOptions,
    finish,
    gain_field,
    laser_light,
    room_light,
    specular,
)
from bookbot_bt.perception.sensor import SensorModel

F32 = NDArray[np.float32]


def _ray_bounds(a: F32, b: F32) -> tuple[tuple[F32, F32], tuple[F32, F32]]:
    return (a.min(axis=0), a.max(axis=0)), (b.min(axis=1), b.max(axis=1))


def cast_scene(
    scene: ShelfScene, T_shelf_camera: Any, sensor: SensorModel
) -> tuple[HitBuffer, tuple[F32, F32, F32]]:
    """The nearest surface behind every pixel, and the rays' directions in S."""
    T = np.asarray(T_shelf_camera, dtype=np.float64)
    if T.shape != (4, 4):
        raise ValueError("T_shelf_camera must be a 4 x 4 matrix")
    a, b = sensor.pixel_rays()
    bounds = sensor.cached("render.ray_bounds", lambda: _ray_bounds(a, b))
    R = T[:3, :3].astype(np.float32)
    d = (
        R[0, 0] + R[0, 1] * a + R[0, 2] * b,
        R[1, 0] + R[1, 1] * a + R[1, 2] * b,
        R[2, 0] + R[2, 1] * a + R[2, 2] * b,
    )
    hits = HitBuffer.empty((sensor.height, sensor.width))
    cast_fixed(scene, list(T[:3, 3]), d, hits)
    cast_books(scene.books, T, a, b, hits, bounds[0], bounds[1])
    return hits, d


def render_pair(
    scene: ShelfScene,
    T_shelf_camera: Any,
    sensor: SensorModel,
    rng: np.random.Generator,
    options: RenderOptions | None = None,
) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
    """The laser-on and laser-off 8-bit frames, shape (height, width) of the sensor.

    Args:
        scene: the shelf board and its books, in S.
        T_shelf_camera: 4 x 4 pose of the camera frame C in S (any pose).
        sensor: the camera (with its lens distortion) and the laser plane (in C).
        rng: the source of sensor noise.
        options: exposure, laser strength, blur, noise, ghost reflection.
    """
    opts = options or RenderOptions()
    T = np.asarray(T_shelf_camera, dtype=np.float64)
    hits, d = cast_scene(scene, T, sensor)
    origin = T[:3, 3].astype(np.float32)
    s = np.where(np.isfinite(hits.s), hits.s, np.float32(0.0))
    px = origin[0] + s * d[0]
    py = origin[1] + s * d[1]
    pz = origin[2] + s * d[2]
    if scene.murals:
        front = (hits.obj >= 0) & (hits.nx < -0.5)
        for mural in scene.murals:
            hits.albedo[front] *= mural.factor(py[front], pz[front])
    normal = (hits.nx, hits.ny, hits.nz)
    plain = room_light(normal, hits.albedo, px, opts)
    glossy = hits.gloss > 0
    if glossy.any():
        light = np.asarray(opts.light_dir, np.float64)
        light = light / np.linalg.norm(light)
        norm = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        to_eye = (
            -d[0][glossy] / norm[glossy],
            -d[1][glossy] / norm[glossy],
            -d[2][glossy] / norm[glossy],
        )
        to_light = tuple(np.float32(c) for c in light)
        lobe = specular(
            (hits.nx[glossy], hits.ny[glossy], hits.nz[glossy]),
            (to_light[0], to_light[1], to_light[2]),
            to_eye,
            opts.specular_power,
        )
        plain[glossy] += np.float32(opts.exposure) * hits.gloss[glossy] * lobe
    plain[hits.obj == NOTHING] = np.float32(opts.exposure * 0.03)
    gain = gain_field(plain.shape, opts)
    if gain is not None:
        plain *= gain

    # the laser sheet, in S
    R = T[:3, :3]
    plane_n = R @ sensor.laser_normal
    plane_d = sensor.laser_offset_m + float(plane_n @ T[:3, 3])
    projector = R @ sensor.projector_origin + T[:3, 3]
    dist = px * np.float32(plane_n[0]) + py * np.float32(plane_n[1]) + pz * np.float32(plane_n[2])
    near = np.isfinite(hits.s) & (np.abs(dist - np.float32(plane_d)) < 4 * opts.sheet_sigma_m)
    laser_only = np.zeros_like(plain)
    idx = np.nonzero(near)
    if len(idx[0]):
        points = np.column_stack([px[idx], py[idx], pz[idx]]).astype(np.float64)
        normal_n = np.column_stack([hits.nx[idx], hits.ny[idx], hits.nz[idx]]).astype(np.float64)
        value = laser_light(
            points,
            normal_n,
            hits.albedo[idx].astype(np.float64),
            projector,
            plane_n,
            plane_d,
            opts,
            gloss=hits.gloss[idx].astype(np.float64),
            eye=T[:3, 3],
        )
        lit = value > 0.5
        shadow = np.zeros(len(points), bool)
        shadow[lit] = occluded(scene.books, projector, points[lit])
        laser_only[idx] = np.where(shadow, 0.0, value).astype(np.float32)
    if opts.speckle > 0:
        grain = rng.standard_normal((plain.shape[0] // 2 + 1, plain.shape[1] // 2 + 1))
        grain_f = cv2.resize(grain.astype(np.float32), (plain.shape[1], plain.shape[0]))
        laser_only *= np.maximum(1.0 + np.float32(opts.speckle) * grain_f, np.float32(0.0))
    if opts.vignette > 0:
        vig = gain_field(plain.shape, RenderOptions(vignette=opts.vignette))
        if vig is not None:
            laser_only *= vig
    if opts.ghost_gain > 0 and opts.ghost_cols[1] > opts.ghost_cols[0]:
        c0, c1 = opts.ghost_cols
        ghost = np.roll(laser_only[:, c0:c1], opts.ghost_shift_px, axis=0)
        laser_only[:, c0:c1] += np.float32(opts.ghost_gain) * ghost
    laser = finish(plain + laser_only, opts, rng)
    return laser, finish(plain, opts, rng)
