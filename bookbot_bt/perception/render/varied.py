"""Shelves drawn with the factors of `variation.FACTORS`: `varied_shelf`, `varied_view`.

The nominal shelf (no factor on): upright grey books A5 to A4, 12 to 50 mm thick, edges
rounded 2 to 4 mm, gaps from touching to 40 mm, spine depths +-5 mm, random titles. Each
geometry factor widens one part of it:

- ``profile``: per book a square (0-1 mm), rounded (2-6 mm) or sharp box (0 mm) edge;
- ``seams``: neighbours touching (0-0.3 mm) at one depth (+-0.3 mm), edges of 0-3 mm
  (the groove's depth), worn cover edges;
- ``gaps``: gaps uniform in 0-10 mm;
- ``leans``: 35 % of the books lean 3-30 deg, resting on the neighbour they lean toward;
- ``fill``: touching neighbours only (0-0.3 mm), the board full;
- ``ends``: the row starts against a side panel and the view looks at that end;
- ``sizes``: thickness log-uniform from 6 to 70 mm;
- ``appearance`` and ``titles``: each book's :class:`BookLook`, and prints across
  neighbouring spines.

Draws are made in a fixed order whatever the factors, so that the same generator state
gives related shelves for a factor's row and the all-factors mix.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.looks import BookLook, series_murals
from bookbot_bt.perception.render.scene import BookBox, ShelfScene, book_pose, translation
from bookbot_bt.perception.render.shelves import SIZES_M, _clearance, _section, scan_pose
from bookbot_bt.perception.render.variation import check_factors

FloatArray = NDArray[np.float64]


def _gap_m(rng: np.random.Generator, on: frozenset[str]) -> float:
    kind, touching, wide, nominal = rng.uniform(), rng.uniform(0, 3e-4), rng.uniform(0, 0.01), 0.0
    if kind < 0.35:
        nominal = float(rng.uniform(0.0, 0.0005))
    elif kind < 0.5:
        nominal = float(rng.uniform(0.0005, 2e-3))
    elif kind < 0.75:
        nominal = float(rng.uniform(2e-3, 5e-3))
    else:
        nominal = float(rng.uniform(5e-3, 0.04))
    if "fill" in on or ("seams" in on and kind < 0.6):
        return float(touching)
    if "gaps" in on:
        return float(wide)
    return nominal


def _radius_m(rng: np.random.Generator, on: frozenset[str]) -> float:
    kind = rng.uniform()
    square, rounded, seam = rng.uniform(0, 1e-3), rng.uniform(2e-3, 6e-3), rng.uniform(0, 3e-3)
    nominal = float(rng.uniform(0.002, 0.004))
    if "profile" in on:
        return 0.0 if kind < 0.25 else float(square if kind < 0.6 else rounded)
    if "seams" in on:
        return float(seam)
    return nominal


def varied_shelf(
    rng: np.random.Generator,
    factors: Iterable[str] = (),
    *,
    shelf_length_m: float = 0.9,
) -> ShelfScene:
    """A board filled from its left end (+y) to its right end, drawn with ``factors``."""
    on = check_factors(factors)
    half = shelf_length_m / 2
    y = half - (0.0005 if "ends" in on else 0.01)
    books: list[BookBox] = []
    prev: FloatArray | None = None
    prev_lean = 0.0
    while True:
        t_nominal = float(rng.uniform(0.012, 0.050))
        t_wide = float(math.exp(rng.uniform(math.log(0.006), math.log(0.070))))
        t = t_wide if "sizes" in on else t_nominal
        h, depth = SIZES_M[int(rng.integers(len(SIZES_M)))]
        h += float(rng.uniform(-0.005, 0.005))
        leans = rng.uniform() < 0.35
        lean_rad = float(rng.choice([-1.0, 1.0]) * math.radians(rng.uniform(3.0, 30.0)))
        lean = lean_rad if "leans" in on and leans else 0.0
        x_s = float(rng.uniform(-0.005, 0.005))
        flush = float(rng.uniform(-0.0003, 0.0003))
        if "seams" in on or "fill" in on:
            x_s = flush
        radius = _radius_m(rng, on)
        gap = _gap_m(rng, on)
        if lean > 0 or prev_lean < 0:
            gap = 0.0  # it rests on the neighbour it leans toward
        look = BookLook.sample(rng, on)
        seed = int(rng.integers(1 << 30))
        trial = look.apply(BookBox(book_pose(x_s, 0.0, lean, t), t, h, depth, radius, 0.39, seed))
        section = _section(trial)
        shift = y - section[:, 0].max() if prev is None else _clearance(prev, section) - gap
        book = trial.moved(translation(0.0, shift, 0.0) @ trial.T_shelf_book)
        section = _section(book)
        if section[:, 0].min() < -half + 0.0005:
            break
        books.append(book)
        prev = section
        prev_lean = lean
    murals = series_murals(tuple(books), rng) if "titles" in on else ()
    return ShelfScene(tuple(books), shelf_length_m=shelf_length_m, murals=murals)


def varied_view(
    rng: np.random.Generator, scene: ShelfScene, factors: Iterable[str] = ()
) -> FloatArray:
    """T_shelf_camera of a wavering scan of ``scene``: anywhere along the board, or at one
    of its ends with the ``ends`` factor."""
    on = check_factors(factors)
    half = scene.shelf_length_m / 2
    y_any = float(rng.uniform(-0.25, 0.25))
    y_end = float(rng.choice([-1.0, 1.0]) * (half - rng.uniform(0.06, 0.13)))
    return scan_pose(y_end if "ends" in on else y_any, rng=rng)
