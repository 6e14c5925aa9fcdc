"""Calibration frames: chessboards (camera calibration) and flat boards (laser plane).

A board frame P has the board in its plane z = 0 and its normal +z toward the camera;
``T_camera_board`` is its pose in the camera frame C. :func:`facing_board` builds one.
Chessboard inner corners lie at (i * square_m, j * square_m, 0), i < cols, j < rows.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.scene import rot_x, rot_y, rot_z, translation
from bookbot_bt.perception.render.shading import RenderOptions, finish, laser_light, room_light
from bookbot_bt.perception.sensor import SensorModel

F32 = NDArray[np.float32]
FloatArray = NDArray[np.float64]


def facing_board(
    distance_m: float,
    *,
    yaw: float = 0.0,
    pitch: float = 0.0,
    roll: float = 0.0,
    offset_m: tuple[float, float] = (0.0, 0.0),
) -> FloatArray:
    """T_camera_board of a board ``distance_m`` ahead, its normal toward the camera, turned."""
    # P's z (normal) = -x of C, P's x = -y of C (image right), P's y = -z of C (image down)
    base = np.eye(4)
    base[:3, :3] = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    T: FloatArray = (
        translation(distance_m, offset_m[0], offset_m[1])
        @ rot_z(yaw)
        @ rot_y(pitch)
        @ rot_x(roll)
        @ base
    )
    return T


def _sub_rays(sensor: SensorModel, n: int) -> tuple[F32, F32]:
    """Rays (a, b) of n x n sub-samples per distorted pixel, shape (h, w, n * n)."""

    def build() -> tuple[F32, F32]:
        offsets = (np.arange(n) + 0.5) / n - 0.5
        oc, orow = np.meshgrid(offsets, offsets)
        cols, rows = np.meshgrid(np.arange(sensor.width), np.arange(sensor.height))
        pc = (cols[..., None] + oc.ravel()).ravel()
        pr = (rows[..., None] + orow.ravel()).ravel()
        rect = sensor.undistort_pixels(np.column_stack([pc, pr]))
        shape = (sensor.height, sensor.width, n * n)
        a = (-(rect[:, 0] - sensor.cx) / sensor.fx).reshape(shape).astype(np.float32)
        b = (-(rect[:, 1] - sensor.cy) / sensor.fy).reshape(shape).astype(np.float32)
        return a, b

    return sensor.cached(f"render.sub_rays.{n}", build)


def _hit_board(T: FloatArray, a: F32, b: F32) -> tuple[F32, F32, F32]:
    """Ray depth s and board coordinates (u, v) where rays (1, a, b) meet the board."""
    n = T[:3, 2]
    p0 = T[:3, 3]
    denom = n[0] + n[1] * a + n[2] * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (float(n @ p0) / denom).astype(np.float32)
    s = np.where(s > 0, s, np.inf).astype(np.float32)
    rel = [s * c - float(p0[k]) for k, c in enumerate((np.float32(1.0), a, b))]
    u = T[0, 0] * rel[0] + T[1, 0] * rel[1] + T[2, 0] * rel[2]
    v = T[0, 1] * rel[0] + T[1, 1] * rel[1] + T[2, 1] * rel[2]
    return s, u.astype(np.float32), v.astype(np.float32)


def render_chessboard(
    sensor: SensorModel,
    T_camera_board: FloatArray,
    rng: np.random.Generator,
    *,
    board: tuple[int, int] = (9, 6),
    square_m: float = 0.025,
    supersample: int = 3,
    noise_sigma: float = 2.0,
) -> NDArray[np.uint8]:
    """An 8-bit frame of a chessboard with ``board`` inner corners (cols, rows), antialiased."""
    a, b = _sub_rays(sensor, supersample)
    s, u, v = _hit_board(np.asarray(T_camera_board, np.float64), a, b)
    cols, rows = board
    m = np.floor(u / square_m) + 1
    n = np.floor(v / square_m) + 1
    on_board = (m >= -1) & (m <= cols + 1) & (n >= -1) & (n <= rows + 1) & np.isfinite(s)
    pattern = (m >= 0) & (m <= cols) & (n >= 0) & (n <= rows)
    black = pattern & ((m + n) % 2 == 0)
    value = np.where(on_board, np.where(black, 20.0, 210.0), 60.0).mean(axis=2)
    image = value.astype(np.float32)
    return finish(image, RenderOptions(blur_sigma_px=0.5, noise_sigma=noise_sigma), rng)


def render_flat_board(
    sensor: SensorModel,
    T_camera_board: FloatArray,
    rng: np.random.Generator,
    *,
    albedo: float = 0.45,
    options: RenderOptions | None = None,
) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
    """Laser-on and laser-off frames of a flat board filling the view (laser calibration)."""
    opts = options or RenderOptions()
    a, b = sensor.pixel_rays()
    T = np.asarray(T_camera_board, np.float64)
    s, _, _ = _hit_board(T, a, b)
    n = T[:3, 2]
    normal = (
        np.full(s.shape, n[0], np.float32),
        np.full(s.shape, n[1], np.float32),
        np.full(s.shape, n[2], np.float32),
    )
    alb = np.full(s.shape, albedo, np.float32)
    # room light as seen from C: light from behind the camera and above
    plain = room_light(normal, alb, np.zeros_like(s), RenderOptions(light_dir=(-1.0, 0.0, 0.3)))
    finite = np.isfinite(s)
    idx = np.nonzero(finite)
    points = np.column_stack([s[idx], s[idx] * a[idx], s[idx] * b[idx]]).astype(np.float64)
    lit = laser_light(
        points,
        np.tile(n, (len(points), 1)),
        np.full(len(points), albedo),
        sensor.projector_origin,
        sensor.laser_normal,
        sensor.laser_offset_m,
        opts,
    )
    laser_only = np.zeros_like(plain)
    laser_only[idx] = lit.astype(np.float32)
    return finish(plain + laser_only, opts, rng), finish(plain, opts, rng)
