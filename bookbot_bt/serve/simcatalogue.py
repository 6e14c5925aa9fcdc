"""The catalogue of the simulated library: its books as a library would list them.

Made from the same seed as the simulated world, so every book the robot can see has an
entry: the title printed on its spine, a made-up author and call number
(`bookbot_bt.library.catalogue.book_label`), and where it was shelved (the spine's middle
at the scan's stripe height, rounded to the millimetre: where the book should stand; a
book pushed since then is elsewhere).
"""

from __future__ import annotations

import math

import numpy as np

from bookbot_bt.config import RobotConfig
from bookbot_bt.library import LibraryMap
from bookbot_bt.library.catalogue import CatalogueEntry, book_label

#: Height above the board where a spine's position is taken (the scan's laser stripe).
SPINE_HEIGHT_M = 0.11


def sim_catalogue(config: RobotConfig) -> list[CatalogueEntry]:
    """Every book of the simulated library of ``config``, shelf by shelf, left to right."""
    from bookbot_bt.drivers.sim.books import board_books
    from bookbot_bt.drivers.sim.geometry import extent_at
    from bookbot_bt.drivers.sim.settings import SimSettings

    settings = SimSettings.from_mapping(config.sim, source=config.source)
    library = LibraryMap.load(config.library_path)
    entries: list[CatalogueEntry] = []
    for shelf in library.shelves.values():
        for board in shelf.boards:
            for book in board_books(shelf, board.index, settings):
                low, high = extent_at(book.section(), np.array([SPINE_HEIGHT_M]))
                centre_m = 0.5 * (float(low[0]) + float(high[0]))
                if not math.isfinite(centre_m):
                    centre_m = float(book.T_shelf_book[1, 3])
                label = book_label(shelf.id, board.index, book.index, settings.seed)
                entries.append(
                    CatalogueEntry(
                        id=book.id,
                        title=book.title or label.title,
                        author=label.author,
                        call_number=label.call_number,
                        shelf=shelf.id,
                        board=board.index,
                        position_m=round(centre_m, 3),
                    )
                )
    return entries
