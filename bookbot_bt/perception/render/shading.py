"""Lighting of ray-cast surfaces: room light for both frames, the laser sheet for one.

The laser sheet has a Gaussian profile across its plane (``sheet_sigma_m``); a surface
point receives it only when the segment from the projector is free (shadows), with
Lambert's cosine and the inverse-square fall-off; glossy surfaces add a Blinn-Phong
specular lobe to both lights. The camera then blurs (its point-spread function and, when
it moves, a line of motion blur), light above full scale blooms into its neighbours, the
sensor adds read and shot noise and clips at 255 (saturation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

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
        specular_power: Blinn-Phong exponent of glossy surfaces.
        light_gradient: the room light's relative change across the image, (left to
            right, top to bottom): gain ``1 + g_c (2 col / w - 1) + g_r (2 row / h - 1)``.
        vignette: relative darkening of the image corners (both frames).
        bloom_gain: share of the light above full scale that spills into neighbours
            (blooming of a saturated stripe; laser frame).
        bloom_sigma_px: reach of that spill (1 sigma, px).
        motion_blur_px: length of a straight motion blur (px; 0 = none).
        motion_angle_rad: its direction in the image (0 = along the rows).
        shot_noise: photon noise, variance in grey levels per grey level of signal.
        speckle: contrast of the laser's speckle (multiplicative, 0 = none).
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
    specular_power: float = 40.0
    light_gradient: tuple[float, float] = (0.0, 0.0)
    vignette: float = 0.0
    bloom_gain: float = 0.0
    bloom_sigma_px: float = 2.5
    motion_blur_px: float = 0.0
    motion_angle_rad: float = 0.0
    shot_noise: float = 0.0
    speckle: float = 0.0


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


def specular(
    normal: tuple[Any, Any, Any],
    to_light: tuple[Any, Any, Any],
    to_eye: tuple[Any, Any, Any],
    power: float,
) -> F32:
    """Blinn-Phong lobe ``max(n . h, 0) ** power`` with h halfway between the unit
    directions toward the light and toward the eye (arrays or broadcastable scalars)."""
    h = [to_light[k] + to_eye[k] for k in range(3)]
    norm = np.sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]) + np.float32(1e-9)
    cos_h = (normal[0] * h[0] + normal[1] * h[1] + normal[2] * h[2]) / norm
    out: F32 = np.maximum(cos_h, np.float32(0.0)).astype(np.float32) ** np.float32(power)
    return out


def laser_light(
    points: NDArray[np.float64],
    normal: NDArray[np.float64],
    albedo: NDArray[np.float64],
    projector: NDArray[np.float64],
    plane_normal: NDArray[np.float64],
    plane_offset_m: float,
    options: RenderOptions,
    *,
    gloss: NDArray[np.float64] | None = None,
    eye: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Grey level added by the laser sheet at surface points (N, 3), before shadows;
    glossy points (``gloss`` > 0) also mirror it toward the camera at ``eye``."""
    dist = points @ plane_normal - plane_offset_m
    profile = np.exp(-0.5 * (dist / options.sheet_sigma_m) ** 2)
    ray = points - projector
    length = np.linalg.norm(ray, axis=1)
    cos_in = np.maximum(-(np.sum(ray * normal, axis=1)) / np.maximum(length, 1e-9), 0.0)
    falloff = (0.27 / np.maximum(length, 1e-3)) ** 2
    out: NDArray[np.float64] = options.laser_gain * albedo * cos_in * falloff * profile
    if gloss is not None and eye is not None and np.any(gloss > 0):
        to_light = -ray / np.maximum(length, 1e-9)[:, None]
        view = eye - points
        to_eye = view / np.maximum(np.linalg.norm(view, axis=1), 1e-9)[:, None]
        lobe = specular(
            (normal[:, 0], normal[:, 1], normal[:, 2]),
            (to_light[:, 0], to_light[:, 1], to_light[:, 2]),
            (to_eye[:, 0], to_eye[:, 1], to_eye[:, 2]),
            options.specular_power,
        )
        out = out + options.laser_gain * gloss * lobe * (cos_in > 0) * falloff * profile
    return out


def gain_field(shape: tuple[int, int], options: RenderOptions) -> F32 | None:
    """The room light's gradient and the lens's vignetting as a gain per pixel, or None."""
    g_c, g_r = options.light_gradient
    if g_c == 0 and g_r == 0 and options.vignette == 0:
        return None
    h, w = shape
    u = (2.0 * np.arange(w, dtype=np.float32) / max(w - 1, 1) - 1.0)[None, :]
    v = (2.0 * np.arange(h, dtype=np.float32) / max(h - 1, 1) - 1.0)[:, None]
    gain = 1.0 + np.float32(g_c) * u + np.float32(g_r) * v
    gain = gain * (1.0 - np.float32(options.vignette) * 0.5 * (u * u + v * v))
    out: F32 = np.maximum(gain, np.float32(0.05)).astype(np.float32)
    return out


def _motion_kernel(length_px: float, angle_rad: float) -> F32:
    size = int(np.ceil(length_px)) * 2 + 3
    kernel = np.zeros((size, size), np.float32)
    c = size // 2
    steps = max(int(np.ceil(length_px * 4)), 2)
    for t in np.linspace(-0.5, 0.5, steps):
        x = c + t * length_px * np.cos(angle_rad)
        y = c + t * length_px * np.sin(angle_rad)
        x0, y0 = int(np.floor(x)), int(np.floor(y))
        fx, fy = x - x0, y - y0
        kernel[y0, x0] += (1 - fx) * (1 - fy)
        kernel[y0, x0 + 1] += fx * (1 - fy)
        kernel[y0 + 1, x0] += (1 - fx) * fy
        kernel[y0 + 1, x0 + 1] += fx * fy
    out: F32 = kernel / kernel.sum()
    return out


def finish(image: F32, options: RenderOptions, rng: np.random.Generator) -> NDArray[np.uint8]:
    """Blur by the lens (and motion), bloom, add sensor noise, clip and quantise to 8 bits."""
    work: F32 = image
    if options.blur_sigma_px > 0:
        work = np.asarray(cv2.GaussianBlur(image, (0, 0), options.blur_sigma_px), np.float32)
    if options.motion_blur_px > 0:
        kernel = _motion_kernel(options.motion_blur_px, options.motion_angle_rad)
        work = np.asarray(cv2.filter2D(work, -1, kernel), np.float32)
    if options.bloom_gain > 0:
        excess = np.maximum(work - np.float32(255.0), np.float32(0.0))
        if excess.any():
            spill = cv2.GaussianBlur(excess, (0, 0), options.bloom_sigma_px)
            work = work + np.float32(options.bloom_gain) * np.asarray(spill, np.float32)
    if options.noise_sigma > 0 or options.shot_noise > 0:
        noise = rng.standard_normal(image.shape, dtype=np.float32)
        sigma: F32 | np.float32 = np.float32(options.noise_sigma)
        if options.shot_noise > 0:
            signal = np.clip(work, 0.0, 255.0)
            sigma = np.sqrt(sigma * sigma + np.float32(options.shot_noise) * signal)
        work = work + noise * sigma
    out: NDArray[np.uint8] = np.clip(work + 0.5, 0, 255).astype(np.uint8)
    return out
