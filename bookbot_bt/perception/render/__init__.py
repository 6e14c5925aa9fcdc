"""A ray-casting renderer of laser-slit frames of shelves, with known ground truth.

The simulation renders its camera frames with it; the tests and benchmarks of perception
use it for ground truth. Frames follow docs/frames.md.

```python
from bookbot_bt.perception.render import ShelfScene, BookBox, render_pair, ground_truth
book = BookBox(T_shelf_book, thickness_m, height_m, depth_m, edge_radius_m=0.003,
               albedo=0.39, title_seed=7)
# B: origin at the middle of the bottom edge of the spine face, x into the shelf, y along
# the thickness (left), z up; the box spans [0, depth] x [-t/2, t/2] x [0, h]; upright at
# (x_s, y_c): translation(x_s, y_c, 0); leaning: book_pose(x_s, y_c, lean, t).
scene = ShelfScene(books=(book, ...), shelf_length_m=0.9, back_depth_m=0.30,
                   board_above_m=0.34)          # board top at z = 0, back wall at x = back
laser, plain = render_pair(scene, T_shelf_camera, sensor, rng)   # uint8 (h, w) each
truths = ground_truth(scene, T_shelf_camera, sensor)  # BookTruth per book in view, in C
```
`render_pair` ray-casts every pixel of the distorted image (so lens distortion is in the
geometry), lights the laser sheet from the projector's pose (shadows included), blurs,
adds noise and saturates; `RenderOptions` sets exposure, noise and a ghost reflection.
`random_shelf` and `scan_pose` make seeded test scenes; `render_chessboard` and
`render_flat_board` make calibration frames.

Randomised shelves and frames (docs/perception.md, "Variation"): every factor of
``FACTORS`` drawn from its range, seeded and frozen:
```python
variation = RenderVariation.sample(rng, factors=FACTORS)      # frame and sensor factors
scene = varied_shelf(rng, FACTORS)                             # geometry and book looks
T = varied_view(rng, scene, FACTORS)
laser, plain = variation.render(scene, T, sensor, rng)
truths = variation.ground_truth(scene, T, sensor)
look = BookLook.sample(rng, FACTORS); book = look.apply(book)  # one book's look, kept
```
"""

from __future__ import annotations

from bookbot_bt.perception.render.boards import render_chessboard, render_flat_board
from bookbot_bt.perception.render.frames import cast_scene, render_pair
from bookbot_bt.perception.render.looks import BookLook, series_murals
from bookbot_bt.perception.render.scene import (
    BookBox,
    ShelfScene,
    book_pose,
    invert,
    rot_x,
    rot_y,
    rot_z,
    translation,
)
from bookbot_bt.perception.render.shading import RenderOptions
from bookbot_bt.perception.render.shelves import random_shelf, scan_pose
from bookbot_bt.perception.render.texture import PATTERNS, Mural
from bookbot_bt.perception.render.truth import BookTruth, ground_truth
from bookbot_bt.perception.render.variation import FACTORS, FRAME_FACTORS, RenderVariation
from bookbot_bt.perception.render.varied import varied_shelf, varied_view

__all__ = [
    "FACTORS",
    "FRAME_FACTORS",
    "PATTERNS",
    "BookBox",
    "BookLook",
    "BookTruth",
    "Mural",
    "RenderOptions",
    "RenderVariation",
    "ShelfScene",
    "book_pose",
    "cast_scene",
    "ground_truth",
    "invert",
    "random_shelf",
    "render_chessboard",
    "render_flat_board",
    "render_pair",
    "rot_x",
    "rot_y",
    "rot_z",
    "scan_pose",
    "series_murals",
    "translation",
    "varied_shelf",
    "varied_view",
]
