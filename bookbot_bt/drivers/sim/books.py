"""The simulated books: their state in the world, and how a board is filled with them.

A board's books come from the library map when it lists them, otherwise from the seed:
sizes between A5 and A4, ``thickness_min_m`` to ``thickness_max_m`` (12 to 50 mm) thick,
at most 400 g, gaps from touching to ``gap_max_m``, a fraction leaning against the
neighbour they lean toward (or the side panel) by up to ``lean_max``, spine faces spread
over about a centimetre of depth.
Placement is geometric: each book, leaning or not, is slid from the left (+y) until its
cross-section touches what already stands there (book or side panel), then moved right by
its gap; a leaning book rests on its neighbour with no gap at the contact.
Generated rows are rows that can stand (MuJoCo showed the first generator's could not):
no lean below a book's self-standing angle ``atan(t/h)`` (it would right itself), and no
lean its props cannot hold (`bookbot_bt.drivers.sim.tipping`: it would push them over).
"""

from __future__ import annotations

import enum
import math
import zlib
from dataclasses import dataclass, field

import numpy as np

from bookbot_bt.drivers.sim import tipping
from bookbot_bt.drivers.sim.geometry import FloatArray, book_pose, extent_at, section
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.library import BookSpec, Shelf
from bookbot_bt.library.catalogue import book_label


class Place(enum.Enum):
    """Where a book is."""

    SHELF = "shelf"
    GRIPPER = "gripper"
    FLOOR = "floor"


@dataclass
class SimBook:
    """One book of the simulated library (mutable: the world moves it).

    Attributes:
        id: stable name ``SHELF-BOARD-INDEX`` ("A1-1-04"), index from the left at creation.
        shelf, board, index: where it was created.
        thickness_m, height_m, depth_m, mass_kg: its size and mass.
        edge_radius_m, albedo, title_seed: its look in the camera.
        T_shelf_book: pose in its board's shelf frame while on the shelf (or in the hand).
        place: shelf, gripper or floor.
        T_world_book: pose in the world (always kept up to date).
        title: the map's title if it listed one, else the catalogue's made-up one.
    """

    id: str
    shelf: str
    board: int
    index: int
    thickness_m: float
    height_m: float
    depth_m: float
    mass_kg: float
    edge_radius_m: float
    albedo: float
    title_seed: int
    T_shelf_book: FloatArray
    T_world_book: FloatArray
    place: Place = Place.SHELF
    title: str = ""
    moved_m: float = 0.0
    tipped_s: float = -1.0  # when a finger last tipped it (-1: never)
    history: list[str] = field(default_factory=list)
    _bounds: tuple[FloatArray, FloatArray, FloatArray] | None = field(
        default=None, repr=False, compare=False
    )

    def section(self) -> FloatArray:
        """Cross-section (4 x 2, y-z) in the shelf frame."""
        return section(self.T_shelf_book, self.thickness_m, self.height_m)

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        """The box's axis-aligned bounds (low, high) in the shelf frame (cached per pose)."""
        cached = self._bounds
        if cached is not None and cached[0] is self.T_shelf_book:
            return cached[1], cached[2]
        d, t, h = self.depth_m, self.thickness_m / 2, self.height_m
        corners = np.array([[x, y, z] for x in (0.0, d) for y in (-t, t) for z in (0.0, h)])
        points = corners @ self.T_shelf_book[:3, :3].T + self.T_shelf_book[:3, 3]
        low, high = points.min(axis=0), points.max(axis=0)
        self._bounds = (self.T_shelf_book, low, high)
        return low, high

    @property
    def spine_x_m(self) -> float:
        return float(self.T_shelf_book[0, 3])


def generate_specs(
    rng: np.random.Generator, length_m: float, settings: SimSettings
) -> list[BookSpec]:
    """Random book specs for a board of ``length_m`` (their placement may drop the last)."""
    if settings.fill_min > 0.0:
        budget = length_m * float(rng.uniform(settings.fill_min, settings.fill))
    else:
        budget = length_m * float(rng.uniform(0.6, 1.0)) * settings.fill
    specs: list[BookSpec] = []
    used = 0.0
    while True:
        size = float(rng.uniform(0.0, 1.0))
        thickness = float(rng.uniform(settings.thickness_min_m, settings.thickness_max_m))
        height = 0.210 + 0.087 * size + float(rng.uniform(-0.004, 0.006))
        depth = 0.148 + 0.062 * size + float(rng.uniform(-0.003, 0.006))
        volume = thickness * height * depth
        mass = min(0.400, 0.100 + 0.300 * volume / (0.050 * 0.297 * 0.210))
        if rng.uniform() < settings.touching_fraction:
            gap = 0.0
        else:
            gap = settings.gap_max_m * float(rng.uniform(0.02, 1.0)) ** 2
        lean = 0.0
        if rng.uniform() < settings.lean_fraction and settings.lean_max > math.radians(3.0):
            drawn = float(rng.uniform(math.radians(3.0), settings.lean_max))
            lean = _possible_lean(drawn, settings.lean_max, height, thickness)
            if rng.uniform() < 0.3:
                lean = -lean
        spine_x = float(rng.uniform(-0.5, 0.5)) * settings.spine_spread_m
        used += thickness + gap
        if used > budget:
            return specs
        specs.append(BookSpec(thickness, height, depth, mass, gap, lean, spine_x))


def _consistent(specs: list[BookSpec]) -> list[BookSpec]:
    """Leans made physically possible: a book leaning right (-y) needs an upright
    neighbour touching it on the right, so the book after it stands upright at gap 0 and
    the last book of a row does not lean right."""
    out = list(specs)
    for i, spec in enumerate(out):
        if spec.lean < 0:
            if i + 1 >= len(out):
                out[i] = _replace(spec, lean=0.0)
            else:
                out[i + 1] = _replace(out[i + 1], lean=0.0, gap_m=0.0)
    return out


def _replace(spec: BookSpec, **changes: float) -> BookSpec:
    values = {**spec.__dict__, **changes}
    return BookSpec(**values)


def _clearance(left: FloatArray, new: FloatArray) -> float:
    """The largest shift of ``new`` (placed at y offset 0) that
    keeps it right of the polygon ``left``: min over heights of left's min y minus new's
    max y. Both are piecewise linear in height between vertices, so comparing them at
    every vertex height of either polygon is exact."""
    heights = np.concatenate([left[:, 1], new[:, 1]])
    left_low, _ = extent_at(left, heights)
    _, new_high = extent_at(new, heights)
    both = np.isfinite(left_low) & np.isfinite(new_high)
    if not np.any(both):
        return math.inf
    return float(np.min(left_low[both] - new_high[both]))


def place_books(
    specs: list[BookSpec],
    shelf: Shelf,
    board: int,
    first_seed: int,
    friction: float | None = None,
) -> list[SimBook]:
    """Stand ``specs`` on a board from left to right; books that do not fit are left out.

    With ``friction`` (the covers' coefficient; generated rows), every lean is made one
    that can stand (`bookbot_bt.drivers.sim.tipping`): a lean below the book's
    self-standing angle ``atan(t/h)`` (its centre of mass over its base: it would right
    itself) is never drawn (`generate_specs`), and a lean whose props cannot hold it is
    lowered, 1 deg at a time, until they do, or the book stands upright (a lowered lean
    ends upright once below that angle, so this ends)."""
    out = list(_consistent(specs))
    half = shelf.length_m / 2
    while True:
        books = _place(out, shelf, board, first_seed)
        if friction is None:
            return books
        weak = next((b for b in books if not tipping.stands(books, b.index, half, friction)), None)
        if weak is None:
            return books
        out[weak.index] = _lower_lean(out[weak.index])


def _possible_lean(drawn: float, lean_max: float, height_m: float, thickness_m: float) -> float:
    """A drawn lean (from 3 deg to ``lean_max``) spread over the leans the book can rest
    at: from its self-standing angle (+1 deg) to ``lean_max``; 0 if there are none."""
    least = tipping.self_standing_rad(height_m, thickness_m) + math.radians(1.0)
    if least >= lean_max:
        return 0.0
    low = math.radians(3.0)
    if lean_max - low < 1e-9:
        return least
    return least + (drawn - low) / (lean_max - low) * (lean_max - least)


def _lower_lean(spec: BookSpec) -> BookSpec:
    """A lean 1 deg smaller, or upright once below the self-standing angle."""
    lower = abs(spec.lean) - math.radians(1.0)
    if lower <= tipping.self_standing_rad(spec.height_m, spec.thickness_m):
        return _replace(spec, lean=0.0)
    return _replace(spec, lean=math.copysign(lower, spec.lean))


def _place(specs: list[BookSpec], shelf: Shelf, board: int, first_seed: int) -> list[SimBook]:
    """Stand consistent ``specs`` on a board from left to right (see `place_books`)."""
    half = shelf.length_m / 2.0
    clearance = shelf.board(board).clearance_m
    placed: list[FloatArray] = []  # cross-sections of the books already standing
    books: list[SimBook] = []
    T_world_shelf = shelf.T_world_shelf(board)
    for spec in specs:
        T0 = book_pose(0.0, 0.0, spec.lean, spec.thickness_m)
        poly0 = section(T0, spec.thickness_m, spec.height_m)
        shift = half - float(poly0[:, 0].max())  # against the left panel
        for other in placed[-4:]:
            shift = min(shift, _clearance(other, poly0))
        if spec.lean <= 0.0:
            shift -= spec.gap_m
        T = book_pose(spec.spine_x_m, shift, spec.lean, spec.thickness_m)
        poly = section(T, spec.thickness_m, spec.height_m)
        if poly[:, 0].min() < -half or poly[:, 1].max() > clearance - 0.005:
            break
        if spec.spine_x_m + spec.depth_m > shelf.depth_m:
            T = book_pose(shelf.depth_m - spec.depth_m, shift, spec.lean, spec.thickness_m)
        placed.append(poly)
        index = len(books)
        book_id = f"{shelf.id}-{board}-{index:02d}"
        seed = zlib.crc32(book_id.encode()) ^ first_seed
        albedo = 0.33 + 0.12 * ((seed >> 8) % 1000) / 1000.0
        books.append(
            SimBook(
                id=book_id,
                shelf=shelf.id,
                board=board,
                index=index,
                thickness_m=spec.thickness_m,
                height_m=spec.height_m,
                depth_m=spec.depth_m,
                mass_kg=spec.mass_kg,
                edge_radius_m=0.002 + 0.002 * ((seed >> 4) % 100) / 100.0,
                albedo=albedo,
                title_seed=seed & 0x7FFFFFFF,
                T_shelf_book=T,
                T_world_book=T_world_shelf @ T,
                title=spec.title or book_label(shelf.id, board, index, first_seed).title,
            )
        )
    return books


def board_books(shelf: Shelf, board: int, settings: SimSettings) -> list[SimBook]:
    """The books of one board: the map's list, or generated from the seed."""
    listed = list(shelf.board(board).books)
    if not listed and settings.books == "generate":
        key = zlib.crc32(f"{shelf.id}/{board}".encode())
        rng = np.random.default_rng([settings.seed, key])
        specs = generate_specs(rng, shelf.length_m, settings)
        return place_books(specs, shelf, board, settings.seed, settings.paper_friction)
    return place_books(listed, shelf, board, settings.seed)
