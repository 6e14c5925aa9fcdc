"""Spine textures: an albedo multiplier per texel of a book's spine face.

A texture has rows along the spine's height (z, from the bottom) and columns along its
thickness (y, from -t/2), one texel ``TEXEL_M`` square. It multiplies the cover's albedo.
Patterns (``PATTERNS``):

- ``"plain"``: a uniform cover;
- ``"bands"``: horizontal bands across the spine (a publisher's livery);
- ``"checks"``: a check or tartan print, its lines parallel to the edges;
- ``"speckle"``: a mottled, cloth-like cover (blobs of 1 to 4 mm);
- ``"panel"``: a framed panel whose vertical rules run part of the height, a few mm
  inside the edges (decorative lines that are not a book's edge).

A title (given, or random letters from the seed) runs along the spine; ``edge_shade``
darkens (< 1) or lightens (> 1) the outer 0.4 to 1 mm of the face beside each vertical
edge, as a worn or wrapped cover edge does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np
from numpy.typing import NDArray

F32 = NDArray[np.float32]

#: Texel size of the spine's texture, m.
TEXEL_M = 0.0005
PATTERNS = ("plain", "bands", "checks", "speckle", "panel")
LETTERS = "ABCDEFGHIJKLMNOPRSTUVWXYZ "


def _title(tex: F32, rng: np.random.Generator, title: str | None) -> None:
    rows, cols = tex.shape
    margin = max(round(0.003 / TEXEL_M) + 2, round(0.22 * cols))
    if cols - 2 * margin < 6:
        return
    letters = "".join(rng.choice(list(LETTERS), size=int(rng.integers(6, 16))))
    text = title if title else letters  # drawn anyway: a given title keeps the other draws
    band = cols - 2 * margin
    length = int(rows * rng.uniform(0.35, 0.6))
    canvas = np.zeros((band, length), np.uint8)
    scale = band / 30.0
    (text_w, _), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)
    if text_w > length:  # a long given title: smaller letters so that it fits
        scale *= length / text_w
    cv2.putText(
        canvas,
        text,
        (1, int(band * 0.8)),
        cv2.FONT_HERSHEY_SIMPLEX,
        scale,
        255,
        max(1, round(band / 12 * min(1.0, scale * 30.0 / band))),
        cv2.LINE_AA,
    )
    glyphs = np.rot90(canvas, 1).astype(np.float32) / 255.0  # (length, band), rows up z
    z0 = int(rows * rng.uniform(0.3, 0.4))
    ink = float(rng.choice([0.5, 1.7]))
    region = tex[z0 : z0 + length, margin : margin + band]
    region *= 1.0 + (ink - 1.0) * glyphs[: region.shape[0], : region.shape[1]]


def _pattern(tex: F32, rng: np.random.Generator, pattern: str) -> None:
    rows, cols = tex.shape
    if pattern == "bands":
        for _ in range(int(rng.integers(2, 6))):
            z = int(rng.uniform(0.02, 0.95) * rows)
            tex[z : z + int(rng.integers(6, 60))] *= float(rng.uniform(0.4, 1.6))
    elif pattern == "checks":
        pitch = int(rng.integers(6, 24))
        depth = float(rng.uniform(0.15, 0.45))
        r = (np.arange(rows) // pitch) % 2
        c = (np.arange(cols) // pitch) % 2
        tex *= (1.0 - depth * (r[:, None] ^ c[None, :])).astype(np.float32)
    elif pattern == "speckle":
        noise = rng.standard_normal((max(rows // 4, 2), max(cols // 4, 2))).astype(np.float32)
        blobs = cv2.resize(noise, (cols, rows), interpolation=cv2.INTER_CUBIC)
        tex *= np.clip(1.0 + float(rng.uniform(0.08, 0.25)) * blobs, 0.4, 1.8)
    elif pattern == "panel":
        inset = int(rng.integers(4, 10))  # 2 to 5 mm inside the edges
        if cols > 2 * inset + 6:
            z0 = int(rows * rng.uniform(0.05, 0.3))
            z1 = z0 + int(rows * rng.uniform(0.15, 0.35))
            value = float(rng.choice([0.45, 1.6]))
            for rule in (inset, cols - 1 - inset):
                tex[z0:z1, rule : rule + 2] *= value
            tex[z0 : z0 + 2, inset : cols - inset] *= value
            tex[z1 - 2 : z1, inset : cols - inset] *= value
    elif pattern != "plain":
        raise ValueError(f"unknown spine pattern {pattern!r} (expected one of {PATTERNS})")


def spine_texture(
    seed: int,
    thickness_m: float,
    height_m: float,
    *,
    title: str | None = None,
    pattern: str = "plain",
    edge_shade: float = 1.0,
) -> F32:
    """The spine's albedo multiplier (rows along z from the bottom, cols along y)."""
    rng = np.random.default_rng(seed)
    cols = max(4, round(thickness_m / TEXEL_M))
    rows = max(4, round(height_m / TEXEL_M))
    tex = np.ones((rows, cols), np.float32)
    _pattern(tex, rng, pattern)
    _title(tex, rng, title)
    if pattern == "plain":
        for _ in range(int(rng.integers(0, 3))):  # horizontal bands across the spine
            z = int(rng.uniform(0.05, 0.95) * rows)
            tex[z : z + int(rng.integers(4, 20))] *= float(rng.uniform(0.6, 1.4))
    if edge_shade != 1.0:
        band = min(max(1, int(rng.integers(1, 3))), cols // 4)
        tex[:, :band] *= edge_shade
        tex[:, cols - band :] *= edge_shade
    return tex


@dataclass(frozen=True, eq=False)
class Mural:
    """A print running across several neighbouring spines (a series' banner, a title set
    across a box set's spines): text on a band of the shelf frame's y-z plane, applied to
    every spine face it covers, seams included.

    Attributes:
        y_left_m, y_right_m: the band's extent along the shelf's y (left > right).
        z_bottom_m, z_top_m: its extent in height above the board.
        text: the letters, drawn across the band.
        ink: albedo factor of the letters (< 1 dark ink, > 1 light ink).
    """

    y_left_m: float
    y_right_m: float
    z_bottom_m: float
    z_top_m: float
    text: str
    ink: float = 0.45
    texture: F32 = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (self.y_left_m > self.y_right_m and self.z_top_m > self.z_bottom_m):
            raise ValueError("a mural needs y_left_m > y_right_m and z_top_m > z_bottom_m")
        cols = max(4, round((self.y_left_m - self.y_right_m) / TEXEL_M))
        rows = max(4, round((self.z_top_m - self.z_bottom_m) / TEXEL_M))
        canvas = np.zeros((rows, cols), np.uint8)
        scale = rows / 30.0
        (text_w, _), _ = cv2.getTextSize(self.text, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)
        if text_w > cols:
            scale *= cols / text_w
        cv2.putText(
            canvas,
            self.text,
            (1, int(rows * 0.8)),
            cv2.FONT_HERSHEY_SIMPLEX,
            scale,
            255,
            max(1, round(rows / 12)),
            cv2.LINE_AA,
        )
        # the canvas's columns run from the band's left (+y) end; rows from its top
        glyphs = canvas.astype(np.float32) / 255.0
        tex = (1.0 + (self.ink - 1.0) * glyphs).astype(np.float32)
        tex.setflags(write=False)
        object.__setattr__(self, "texture", tex)

    def factor(self, y_m: F32, z_m: F32) -> F32:
        """The albedo factor at shelf points (y, z) (1 outside the band)."""
        rows, cols = self.texture.shape
        c = ((self.y_left_m - y_m) / TEXEL_M).astype(np.int32)
        r = ((self.z_top_m - z_m) / TEXEL_M).astype(np.int32)
        inside = (c >= 0) & (c < cols) & (r >= 0) & (r < rows)
        value = self.texture[np.clip(r, 0, rows - 1), np.clip(c, 0, cols - 1)]
        out: F32 = np.where(inside, value, np.float32(1.0)).astype(np.float32)
        return out
