"""Ray casting of a :class:`ShelfScene`: the nearest surface behind every pixel.

Rays start at one origin (the camera's focal point) with directions ``R @ (1, a, b)``,
where (a, b) per distorted pixel come from :meth:`SensorModel.pixel_rays`, so the lens
distortion is in the geometry. The ray parameter ``s`` is the depth along the camera's
optical axis. Each book is tested only inside its projected image window.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.scene import BookBox, ShelfScene
from bookbot_bt.perception.render.texture import TEXEL_M

F32 = NDArray[np.float32]

#: Object ids of the fixed surfaces in a :class:`HitBuffer`; books are 0, 1, ...
BOARD, WALL, PANEL, NOTHING = -2, -3, -4, -1
#: The brightest a title may be on a cover darker than it (keeps the laser-off frame
#: below saturation); a white cover keeps its own albedo as the bound.
MAX_ALBEDO = 0.72


@dataclass
class HitBuffer:
    """Per pixel (rows, cols): ray depth s, surface normal in S, albedo, object id and
    specular reflectance (gloss)."""

    s: F32
    nx: F32
    ny: F32
    nz: F32
    albedo: F32
    obj: NDArray[np.int16]
    gloss: F32

    @classmethod
    def empty(cls, shape: tuple[int, int]) -> HitBuffer:
        return cls(
            np.full(shape, np.inf, np.float32),
            np.zeros(shape, np.float32),
            np.zeros(shape, np.float32),
            np.zeros(shape, np.float32),
            np.full(shape, 0.05, np.float32),
            np.full(shape, NOTHING, np.int16),
            np.zeros(shape, np.float32),
        )

    def update(
        self,
        window: tuple[slice, slice],
        s: F32,
        normal: tuple[F32 | float, F32 | float, F32 | float],
        albedo: F32 | float,
        obj: int,
        gloss: float = 0.0,
    ) -> None:
        """Keep the new hits (finite ``s``) that are nearer than the stored ones."""
        best = self.s[window]
        closer = s < best
        if not closer.any():
            return
        np.copyto(best, s, where=closer)
        for store, value in zip((self.nx, self.ny, self.nz), normal, strict=False):
            np.copyto(store[window], value, where=closer)
        np.copyto(self.albedo[window], albedo, where=closer)
        np.copyto(self.obj[window], np.int16(obj), where=closer)
        np.copyto(self.gloss[window], np.float32(gloss), where=closer)


def _rect(
    origin: Sequence[float],
    d: tuple[F32, F32, F32],
    axis: int,
    value: float,
    bounds: tuple[tuple[float, float], tuple[float, float]],
) -> F32:
    """Depth s where rays meet the plane coordinate[axis] = value inside bounds; inf else."""
    o = [float(v) for v in origin]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = ((value - o[axis]) / d[axis]).astype(np.float32)
    others = [k for k in range(3) if k != axis]
    ok = s > 1e-4
    for k, (lo, hi) in zip(others, bounds, strict=False):
        c = o[k] + s * d[k]
        ok &= (c >= lo) & (c <= hi)
    out: F32 = np.where(ok, s, np.float32(np.inf))
    return out


def cast_fixed(
    scene: ShelfScene, o: Sequence[float], d: tuple[F32, F32, F32], hits: HitBuffer
) -> None:
    """The board(s), the back wall and the side panels."""
    window = (slice(None), slice(None))
    half = scene.shelf_length_m / 2
    back = scene.back_depth_m
    big = 10.0
    top = scene.board_above_m if scene.board_above_m is not None else big
    thick = scene.board_thickness_m
    a_board, a_wall = scene.board_albedo, scene.wall_albedo
    hits.update(
        window, _rect(o, d, 2, 0.0, ((-big, back), (-half, half))), (0, 0, 1), a_board, BOARD
    )
    hits.update(
        window, _rect(o, d, 0, 0.0, ((-half, half), (-thick, 0.0))), (-1, 0, 0), a_board, BOARD
    )
    hits.update(
        window, _rect(o, d, 0, back, ((-half, half), (-big, big))), (-1, 0, 0), a_wall, WALL
    )
    if scene.board_above_m is not None:
        hits.update(
            window, _rect(o, d, 2, top, ((-big, back), (-half, half))), (0, 0, -1), a_board, BOARD
        )
        hits.update(
            window,
            _rect(o, d, 0, 0.0, ((-half, half), (top, top + thick))),
            (-1, 0, 0),
            a_board,
            BOARD,
        )
    for sign in (-1.0, 1.0):
        hits.update(
            window,
            _rect(o, d, 1, sign * half, ((0.0, back), (-big, big))),
            (0, -sign, 0),
            a_wall,
            PANEL,
        )


def intersect_book(
    book: BookBox, o_B: Sequence[float], d_B: tuple[F32, F32, F32]
) -> tuple[F32, tuple[F32, F32, F32], F32]:
    """Depth s, normal (in B) and texture albedo of rays (in B) against one book.

    The box is slab-tested; rays entering in a rounded corner's quadrant are re-tested
    against its cylinder. Misses get s = inf.
    """
    t, h, depth, r = book.thickness_m, book.height_m, book.depth_m, book.edge_radius_m
    o_B = [float(v) for v in o_B]  # python floats keep the arrays in float32
    lo = (0.0, -t / 2, 0.0)
    hi = (depth, t / 2, h)
    shape = d_B[0].shape
    s_near = np.full(shape, -np.inf, np.float32)
    s_far = np.full(shape, np.inf, np.float32)
    axis = np.zeros(shape, np.int8)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(3):
            # a zero direction component would give 0 * inf = nan: nudge it
            dk = np.where(d_B[k] == 0, np.float32(1e-12), d_B[k])
            inv = np.float32(1.0) / dk
            t1 = (lo[k] - o_B[k]) * inv
            t2 = (hi[k] - o_B[k]) * inv
            near = np.minimum(t1, t2)
            far = np.maximum(t1, t2)
            newer = near > s_near
            axis[newer] = k
            s_near = np.maximum(s_near, near)
            s_far = np.minimum(s_far, far)
    hit = (s_near <= s_far) & (s_near > 1e-4)
    s = np.where(hit, s_near, np.float32(np.inf)).astype(np.float32)
    sign = [np.sign(c).astype(np.float32) for c in d_B]
    nx = np.where(axis == 0, -sign[0], 0).astype(np.float32)
    ny = np.where(axis == 1, -sign[1], 0).astype(np.float32)
    nz = np.where(axis == 2, -sign[2], 0).astype(np.float32)
    # the entry point of a hit; a miss (s = inf) is placed at the origin instead of
    # multiplying inf by a zero direction component (NaN)
    s_hit = np.where(hit, s, np.float32(0.0))
    px = o_B[0] + s_hit * d_B[0]
    py = o_B[1] + s_hit * d_B[1]
    pz = o_B[2] + s_hit * d_B[2]
    if r > 0:
        corner = hit & (px < r) & (np.abs(py) > t / 2 - r)
        if corner.any():
            idx = np.nonzero(corner)
            cy = np.sign(py[idx]).astype(np.float64) * (t / 2 - r)
            # solve from the box entry point (near the circle): well conditioned
            ex, ey = px[idx].astype(np.float64) - r, py[idx].astype(np.float64) - cy
            dx, dy = d_B[0][idx].astype(np.float64), d_B[1][idx].astype(np.float64)
            inside = ex**2 + ey**2 <= r * r
            A = dx * dx + dy * dy
            B = 2 * (ex * dx + ey * dy)
            C = ex * ex + ey * ey - r * r
            disc = B * B - 4 * A * C
            with np.errstate(invalid="ignore", divide="ignore"):
                step = (-B - np.sqrt(disc)) / (2 * A)
            sc = s[idx] + step
            qx = px[idx] + step * dx
            qy = py[idx] + step * dy
            qz = pz[idx] + step * d_B[2][idx]
            ok = (
                (disc >= 0)
                & (step >= -1e-9)
                & (sc <= s_far[idx])
                & (qz >= 0)
                & (qz <= h)
                & (qx <= r + 1e-6)
                & (np.abs(qy) >= t / 2 - r - 1e-6)
            )
            keep = inside & (axis[idx] == 2)
            new_s = np.where(keep, s[idx], np.where(ok, sc, np.inf)).astype(np.float32)
            s[idx] = new_s
            on_arc = ~keep & ok
            nx[idx] = np.where(on_arc, (qx - r) / r, nx[idx])
            ny[idx] = np.where(on_arc, (qy - cy) / r, ny[idx])
            nz[idx] = np.where(on_arc, 0.0, nz[idx])
            py[idx] = np.where(on_arc, qy, py[idx])
            pz[idx] = np.where(on_arc, qz, pz[idx])
    tex = book.texture
    pz = np.where(hit, pz, np.float32(0.0))
    py = np.where(hit, py, np.float32(0.0))
    row = np.clip((pz / TEXEL_M).astype(np.int32), 0, tex.shape[0] - 1)
    col = np.clip(((py + t / 2) / TEXEL_M).astype(np.int32), 0, tex.shape[1] - 1)
    # a light title on a light cover stays below white (the camera's exposure)
    bound = np.float32(max(MAX_ALBEDO, book.albedo))
    albedo = np.minimum(np.float32(book.albedo) * tex[row, col], bound)
    front = nx < -0.5
    albedo = np.where(front | (np.abs(nz) < 0.5), albedo, np.float32(book.albedo * 0.9))
    return s, (nx, ny, nz), albedo.astype(np.float32)


def book_window(
    book: BookBox,
    T_camera_shelf: NDArray[np.float64],
    col_a: tuple[F32, F32],
    row_b: tuple[F32, F32],
) -> tuple[slice, slice] | None:
    """The image window (rows, cols) that can see the book; None when it is out of view."""
    corners = book.corners()
    pc = (T_camera_shelf[:3, :3] @ corners.T).T + T_camera_shelf[:3, 3]
    if np.any(pc[:, 0] <= 1e-3):
        return (slice(None), slice(None)) if np.any(pc[:, 0] > 1e-3) else None
    a = pc[:, 1] / pc[:, 0]
    b = pc[:, 2] / pc[:, 0]
    margin = 2e-3
    amin_col, amax_col = col_a
    bmin_row, bmax_row = row_b
    cols = np.nonzero((amin_col <= a.max() + margin) & (amax_col >= a.min() - margin))[0]
    rows = np.nonzero((bmin_row <= b.max() + margin) & (bmax_row >= b.min() - margin))[0]
    if len(cols) == 0 or len(rows) == 0:
        return None
    return slice(int(rows[0]), int(rows[-1]) + 1), slice(int(cols[0]), int(cols[-1]) + 1)


def cast_books(
    books: tuple[BookBox, ...],
    T_shelf_camera: NDArray[np.float64],
    a: F32,
    b: F32,
    hits: HitBuffer,
    col_a: tuple[F32, F32],
    row_b: tuple[F32, F32],
) -> None:
    """Every book, each inside its window; normals are stored in S."""
    from bookbot_bt.perception.render.scene import invert

    T_camera_shelf = invert(T_shelf_camera)
    for index, book in enumerate(books):
        window = book_window(book, T_camera_shelf, col_a, row_b)
        if window is None:
            continue
        T_book_camera = invert(book.T_shelf_book) @ T_shelf_camera
        M = T_book_camera[:3, :3].astype(np.float32)
        o_B = list(T_book_camera[:3, 3])
        aw, bw = a[window], b[window]
        d_B = tuple(M[k, 0] + M[k, 1] * aw + M[k, 2] * bw for k in range(3))
        s, (nx, ny, nz), albedo = intersect_book(book, o_B, d_B)
        R = book.T_shelf_book[:3, :3].astype(np.float32)
        normal = tuple(R[k, 0] * nx + R[k, 1] * ny + R[k, 2] * nz for k in range(3))
        hits.update(window, s, normal, albedo, index, book.gloss)


def occluded(
    books: tuple[BookBox, ...],
    origin_S: NDArray[np.float64],
    targets_S: NDArray[np.float64],
    skip: int | None = None,
) -> NDArray[np.bool_]:
    """Whether the segment from ``origin_S`` to each target (N, 3) meets a book first."""
    out = np.zeros(len(targets_S), bool)
    if len(targets_S) == 0:
        return out
    for index, book in enumerate(books):
        if index == skip:
            continue
        T_book_shelf = np.linalg.inv(book.T_shelf_book)
        o_B = list(T_book_shelf[:3, :3] @ origin_S + T_book_shelf[:3, 3])
        d = (T_book_shelf[:3, :3] @ (targets_S - origin_S).T).astype(np.float32)
        s, _, _ = intersect_book(book, o_B, (d[0], d[1], d[2]))
        out |= s < 1.0 - 2e-3
    return out
