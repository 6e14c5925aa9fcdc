"""Targets as a user gives them: a catalogue entry, wrong as a library catalogue is.

The bench draws the target from the generated world (it may: ground truth is the judge's),
but hands the robot only what a catalogue says: the shelf, the board, a position along the
board off by up to ``position_error_m`` and a thickness off by up to
``thickness_error_m``. Nothing the robot receives is the true spine position.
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


@dataclass(frozen=True)
class CatalogueEntry:
    """What the robot is told: where the catalogue says the book is."""

    book_id: str  # for the judge only; never passed to the robot
    shelf: str
    board: int
    position_m: float  # shelf y of the book's middle, as the catalogue has it
    thickness_m: float  # the catalogue's thickness
    true_position_m: float  # for the report only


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
    return CatalogueEntry(
        book_id=book.id,
        shelf=shelf.id,
        board=board,
        position_m=round(position, 3),
        thickness_m=round(max(thickness, 0.003), 3),
        true_position_m=centre,
    )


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
