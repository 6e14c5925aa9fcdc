"""The shelf scene the renderer ray-casts: books as boxes with rounded spine edges.

Frames (docs/frames.md): the shelf frame S has its origin at the middle of the board's
front edge on its top surface, x into the shelf, y to the left, z up. A book's frame B has
its origin at the middle of the bottom edge of the spine face, x into the shelf (depth),
y along the thickness (left), z up along the height; the box spans x in [0, depth],
y in [-t/2, t/2], z in [0, h] and its two vertical spine edges (x = 0, y = +-t/2) are
rounded with ``edge_radius_m``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.texture import PATTERNS, Mural, spine_texture

FloatArray = NDArray[np.float64]


def translation(x: float, y: float, z: float) -> FloatArray:
    """The 4 x 4 transform that translates by (x, y, z)."""
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def rot_x(angle: float) -> FloatArray:
    """The 4 x 4 rotation by ``angle`` (rad) about x."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def rot_y(angle: float) -> FloatArray:
    """The 4 x 4 rotation by ``angle`` (rad) about y."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[0, 0], T[0, 2], T[2, 0], T[2, 2] = c, s, -s, c
    return T


def rot_z(angle: float) -> FloatArray:
    """The 4 x 4 rotation by ``angle`` (rad) about z."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[0:2, 0:2] = [[c, -s], [s, c]]
    return T


def invert(T: FloatArray) -> FloatArray:
    """The inverse of a rigid 4 x 4 transform."""
    out = np.eye(4)
    R = T[:3, :3]
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ T[:3, 3]
    return out


def book_pose(spine_x_m: float, y_m: float, lean: float, thickness_m: float) -> FloatArray:
    """T_shelf_book of a book standing on the board (z = 0), leaning by ``lean`` (rad).

    ``lean`` > 0 tips the top toward +y; the book then rests on its bottom +y corner, which
    stays at ``y_m + thickness_m / 2``; ``y_m`` is where its bottom middle would be upright.
    """
    half = thickness_m / 2
    # rotate about x by -lean (top toward +y for lean > 0) about the resting corner
    corner_y = y_m + half if lean >= 0 else y_m - half
    local_corner = np.array([0.0, half if lean >= 0 else -half, 0.0, 1.0])
    R = rot_x(-lean)
    rotated = R @ local_corner
    return translation(spine_x_m, corner_y - rotated[1], -rotated[2]) @ R


@dataclass(frozen=True, eq=False)
class BookBox:
    """One book: a box with rounded vertical spine edges and a title on its spine.

    Attributes:
        T_shelf_book: 4 x 4 pose of the book frame B in the shelf frame S (read-only).
        thickness_m: extent along B's y.
        height_m: extent along B's z.
        depth_m: extent along B's x (into the shelf).
        edge_radius_m: radius of the two rounded vertical spine edges.
        albedo: diffuse reflectance of the cover, 0..1 (about 100/255 for grey books).
        title_seed: seed of the title texture drawn on the spine.
        title: the text printed along the spine (None: random letters from the seed).
        gloss: specular reflectance, 0 (matte) to 1 (a glossy laminated cover): a bright
            streak where the room light or the laser mirrors toward the camera.
        pattern: the cover's print, one of ``texture.PATTERNS``.
        edge_shade: albedo factor of the face's outer 0.5 to 1 mm beside each vertical
            edge (a worn or wrapped cover edge; 1 = none).
    """

    T_shelf_book: FloatArray
    thickness_m: float
    height_m: float
    depth_m: float
    edge_radius_m: float = 0.003
    albedo: float = 0.39
    title_seed: int = 0
    title: str | None = None
    gloss: float = 0.0
    pattern: str = "plain"
    edge_shade: float = 1.0
    texture: NDArray[np.float32] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        T = np.array(self.T_shelf_book, dtype=np.float64)
        if T.shape != (4, 4):
            raise ValueError("T_shelf_book must be a 4 x 4 matrix")
        T.setflags(write=False)
        object.__setattr__(self, "T_shelf_book", T)
        radius = min(self.edge_radius_m, self.thickness_m / 2 - 1e-4, self.depth_m / 2)
        object.__setattr__(self, "edge_radius_m", max(radius, 0.0))
        if self.pattern not in PATTERNS:
            raise ValueError(f"unknown spine pattern {self.pattern!r} (expected {PATTERNS})")
        if not 0.0 <= self.gloss <= 1.0:
            raise ValueError(f"gloss must be within 0 and 1, got {self.gloss}")
        tex = spine_texture(
            self.title_seed,
            self.thickness_m,
            self.height_m,
            title=self.title,
            pattern=self.pattern,
            edge_shade=self.edge_shade,
        )
        tex.setflags(write=False)
        object.__setattr__(self, "texture", tex)

    @property
    def lean(self) -> float:
        """The lean (rad) about the shelf's x axis, positive with the top toward +y."""
        z_axis = self.T_shelf_book[:3, 2]
        return math.atan2(z_axis[1], z_axis[2])

    def corners(self) -> FloatArray:
        """The box's 8 corners in S; shape (8, 3)."""
        t, h, d = self.thickness_m, self.height_m, self.depth_m
        local = np.array(
            [[x, y, z, 1.0] for x in (0.0, d) for y in (-t / 2, t / 2) for z in (0.0, h)]
        )
        out: FloatArray = (self.T_shelf_book @ local.T).T[:, :3]
        return out

    def moved(self, T_shelf_book: Any) -> BookBox:
        """The same book (its look and texture kept) at another pose (the simulation pushes
        and tilts books)."""
        T = np.array(T_shelf_book, dtype=np.float64)
        if T.shape != (4, 4):
            raise ValueError("T_shelf_book must be a 4 x 4 matrix")
        T.setflags(write=False)
        out = copy.copy(self)
        object.__setattr__(out, "T_shelf_book", T)
        return out


@dataclass(frozen=True)
class ShelfScene:
    """One board of a shelf with its books, in the shelf frame S.

    The board's top surface is z = 0 for x in [0, back_depth_m]; its front face spans
    z in [-board_thickness_m, 0]; the back wall is the plane x = back_depth_m; side panels
    stand at y = +-shelf_length_m / 2; a board above (optional) has its bottom surface at
    z = board_above_m. ``murals`` are prints that run across neighbouring spines.
    """

    books: tuple[BookBox, ...]
    shelf_length_m: float = 0.9
    back_depth_m: float = 0.30
    board_above_m: float | None = 0.34
    board_thickness_m: float = 0.02
    board_albedo: float = 0.45
    wall_albedo: float = 0.30
    murals: tuple[Mural, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "books", tuple(self.books))
        object.__setattr__(self, "murals", tuple(self.murals))
