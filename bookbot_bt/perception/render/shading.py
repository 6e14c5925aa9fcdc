"""Lighting of ray-cast surfaces: room light for both frames, the laser sheet for one.

The laser sheet has a Gaussian profile across its plane (``sheet_sigma_m``); a surface
point receives it only when the segment from the projector is free (shadows), with
Lambert's cosine and the inverse-square fall-off. The camera then blurs (its point-spread
function), the sensor adds noise and clips at 255 (saturation).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

F32 = NDArray[np.float32]


@dataclass(frozen=True)
class RenderOptions:
    """Exposure, laser and sensor artefacts of a rendered frame pair.

    Attributes:
        exposure: grey level of a white surface facing the room light.
        ambient: fraction of the room light that reaches every surface.
        light_dir: direction toward the room light, in S (normalised when used).
        laser_gain: grey level added by the sheet's centre on a white surface, 0.27 m away.
        sheet_sigma_m: half-width (1 sigma) of the sheet across its plane.
        blur_sigma_px: the lens's point-spread function.
        noise_sigma: sensor noise, grey levels (1 sigma).
        inside_dim_per_m: darkening of surfaces inside the shelf, per metre of depth.
        ghost_gain: strength of a second, weaker reflection of the stripe (0 = none).
        ghost_shift_px: rows between the stripe and its ghost.
        ghost_cols: the columns [start, stop) where the ghost appears.
    """

    exposure: float = 290.0
    ambient: float = 0.35
    light_dir: tuple[float, float, float] = (-1.0, 0.15, 0.55)
    laser_gain: float = 600.0
    sheet_sigma_m: float = 0.0006
    blur_sigma_px: float = 0.7
    noise_sigma: float = 2.0
    inside_dim_per_m: float = 2.5
    ghost_gain: float = 0.0
    ghost_shift_px: int = 14
    ghost_cols: tuple[int, int] = (0, 0)


def room_light(
    normal: tuple[F32, F32, F32], albedo: F32, depth_in_shelf_m: F32, options: RenderOptions
) -> F32:
    """Grey level (float) of surfaces lit by the room light, before blur and noise."""
    light = np.asarray(options.light_dir, np.float64)
    light = light / np.linalg.norm(light)
    lambert = np.maximum(
        normal[0] * np.float32(light[0])
        + normal[1] * np.float32(light[1])
        + normal[2] * np.float32(light[2]),
        np.float32(0.0),
    )
    shade = np.float32(options.ambient) + np.float32(1.0 - options.ambient) * lambert
    dim = np.clip(
        1.0 - options.inside_dim_per_m * np.maximum(depth_in_shelf_m - 0.03, 0.0), 0.3, 1.0
    ).astype(np.float32)
    out: F32 = np.float32(options.exposure) * albedo * shade * dim
    return out


def laser_light(
    points: NDArray[np.float64],
    normal: NDArray[np.float64],
    albedo: NDArray[np.float64],
    projector: NDArray[np.float64],
    plane_normal: NDArray[np.float64],
    plane_offset_m: float,
    options: RenderOptions,
) -> NDArray[np.float64]:
    """Grey level added by the laser sheet at surface points (N, 3), before shadows."""
    dist = points @ plane_normal - plane_offset_m
    profile = np.exp(-0.5 * (dist / options.sheet_sigma_m) ** 2)
    ray = points - projector
    length = np.linalg.norm(ray, axis=1)
    cos_in = np.maximum(-(np.sum(ray * normal, axis=1)) / np.maximum(length, 1e-9), 0.0)
    falloff = (0.27 / np.maximum(length, 1e-3)) ** 2
    out: NDArray[np.float64] = options.laser_gain * albedo * cos_in * falloff * profile
    return out


def finish(image: F32, options: RenderOptions, rng: np.random.Generator) -> NDArray[np.uint8]:
    """Blur by the lens, add sensor noise, clip and quantise to 8 bits."""
    work: F32 = image
    if options.blur_sigma_px > 0:
        work = np.asarray(cv2.GaussianBlur(image, (0, 0), options.blur_sigma_px), np.float32)
    if options.noise_sigma > 0:
        noise = rng.standard_normal(image.shape, dtype=np.float32)
        work = work + noise * np.float32(options.noise_sigma)
    out: NDArray[np.uint8] = np.clip(work + 0.5, 0, 255).astype(np.uint8)
    return out
