"""Targets as a user gives them: a catalogue entry, wrong as a library catalogue is.

The bench draws the target from the generated world (it may: ground truth is the judge's),
but hands the robot only what a catalogue says: the shelf, the board, a position along the
board off by up to ``position_error_m`` and a thickness off by up to
``thickness_error_m``, and the catalogue's row around it (`catalogue_row`). Nothing the
robot receives is the true spine position.

The row is what a library holds because it shelves by call number: the records of the
``ROW_NEIGHBOURS`` books on either side of the target in call-number order, each with its
thickness off by up to ``thickness_error_m`` like the target's. Its error model: a
neighbour standing on the board is missing from the list with probability
``UNLISTED_P`` (a misshelved book, one the catalogue does not place there), and with
probability ``ABSENT_P`` per neighbour the list holds a book that is not on the board
(taken off by a reader or shelved elsewhere), of a thickness drawn like the world's
books. The list never says where a book stands: positions come only with the target's
own entry, wrong by up to ``position_error_m``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.bench.suite import Suite

#: Height above the board where a book's position along the board is taken, m.
SPINE_HEIGHT_M = 0.11
#: "Thin": stacks of two books are injected on books up to this thick, m.
THIN_M = 0.025
#: A neighbour taken instead must fit the fingers opened for the target: at most this
#: thicker than it, m.
FITS_M = 0.004
#: Catalogue records listed on either side of the target (call-number order).
ROW_NEIGHBOURS = 3
#: Chance that a neighbour on the board is missing from the catalogue's row (misshelved).
UNLISTED_P = 0.05
#: Chance, per listed neighbour, of an extra record whose book is not on the board.
ABSENT_P = 0.05


@dataclass(frozen=True)
class CatalogueEntry:
    """What the robot is told: where the catalogue says the book is."""

    book_id: str  # for the judge only; never passed to the robot
    shelf: str
    board: int
    position_m: float  # shelf y of the book's middle, as the catalogue has it
    thickness_m: float  # the catalogue's thickness
    true_position_m: float  # for the report only
    #: the catalogue's thicknesses of the books around it in call-number order, left to
    #: right (the target's own among them, at ``row_index``), m
    row_m: tuple[float, ...] = ()
    row_index: int = 0


def world_config(suite: Suite, seed: int, world: str | None = None) -> Any:
    """The robot config of one trial: the shipped one with the suite's sim section."""
    from bookbot_bt.config import load_config

    sim = {**suite.sim, "seed": seed}
    if world is not None:
        sim["world"] = world
    return load_config(None).with_sim(**sim)


def choose_target(suite: Suite, seed: int, fault: str = "") -> CatalogueEntry:
    """Draw the target of trial ``seed`` and the catalogue's (wrong) entry for it."""
    from bookbot_bt.drivers.sim.books import board_books
    from bookbot_bt.drivers.sim.settings import SimSettings
    from bookbot_bt.library import LibraryMap

    config = world_config(suite, seed)
    library = LibraryMap.load(config.library_path)
    settings = SimSettings.from_mapping(config.sim, source=config.source)
    rng = np.random.default_rng([seed, 7])
    shelves = [library.shelf(s) for s in (suite.targets.shelves or tuple(library.shelves))]
    places = [
        (shelf, board.index)
        for shelf in shelves
        for board in shelf.boards
        if suite.targets.boards is None or board.index in suite.targets.boards
    ]
    if not places:
        raise ValueError(f"suite {suite.name}: no board matches targets.shelves/boards")
    for _ in range(50):
        shelf, board = places[int(rng.integers(len(places)))]
        books = board_books(shelf, board, settings)
        candidates = _candidates(books, shelf.length_m, suite.targets.end_margin_m, fault)
        if candidates:
            break
    else:
        raise ValueError(f"suite {suite.name}, seed {seed}: no book to fetch")
    book, centre = candidates[int(rng.integers(len(candidates)))]
    error = suite.targets.position_error_m * float(rng.uniform(-1.0, 1.0))
    half = shelf.length_m / 2.0
    position = min(half, max(-half, centre + error))
    thickness = book.thickness_m + suite.targets.thickness_error_m * float(rng.uniform(-1, 1))
    row, index = catalogue_row(
        books,
        books.index(book),
        round(max(thickness, 0.003), 3),
        suite.targets.thickness_error_m,
        np.random.default_rng([seed, 11]),
        (settings.thickness_min_m, settings.thickness_max_m),
    )
    return CatalogueEntry(
        book_id=book.id,
        shelf=shelf.id,
        board=board,
        position_m=round(position, 3),
        thickness_m=round(max(thickness, 0.003), 3),
        true_position_m=centre,
        row_m=row,
        row_index=index,
    )


def catalogue_row(
    books: list[Any],
    index: int,
    thickness_m: float,
    error_m: float,
    rng: np.random.Generator,
    thickness_range_m: tuple[float, float],
) -> tuple[tuple[float, ...], int]:
    """The catalogue's row around ``books[index]`` (the board's books, left to right) and
    the target's place in it, with the error model of the module's docstring."""

    def record(book: Any) -> float:
        return round(max(float(book.thickness_m) + error_m * float(rng.uniform(-1, 1)), 0.003), 3)

    def side(neighbours: list[Any]) -> list[float]:  # nearest first
        out: list[float] = []
        for book in neighbours:
            if len(out) >= ROW_NEIGHBOURS:
                break
            if rng.uniform() < ABSENT_P:
                out.append(round(float(rng.uniform(*thickness_range_m)), 3))
            if rng.uniform() >= UNLISTED_P:
                out.append(record(book))
        return out[:ROW_NEIGHBOURS]

    left = side(books[index - 1 :: -1] if index > 0 else [])
    right = side(books[index + 1 :])
    return (*reversed(left), thickness_m, *right), len(left)


def _candidates(
    books: list[Any], length_m: float, margin_m: float, fault: str
) -> list[tuple[Any, float]]:
    from bookbot_bt.drivers.sim.geometry import extent_at

    half = length_m / 2.0 - margin_m
    out = []
    for i, book in enumerate(books):
        low, high = extent_at(book.section(), np.array([SPINE_HEIGHT_M]))
        centre = 0.5 * (float(low[0]) + float(high[0]))
        if not math.isfinite(centre):
            centre = float(book.T_shelf_book[1, 3])
        if margin_m > 0.0 and abs(centre) > half:
            continue
        neighbours = [books[j] for j in (i - 1, i + 1) if 0 <= j < len(books)]
        if fault in ("stack", "neighbour") and not neighbours:
            continue
        if fault == "neighbour" and not any(
            n.thickness_m <= book.thickness_m + FITS_M for n in neighbours
        ):
            continue
        if fault == "stack" and not (
            book.thickness_m <= THIN_M and any(n.thickness_m <= THIN_M for n in neighbours)
        ):
            continue
        out.append((book, centre))
    if fault == "stack" and not out:
        return _candidates(books, length_m, margin_m, "neighbour")
    return out
