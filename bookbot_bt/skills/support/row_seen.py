"""The row of items the books seen on a board make, left to right: books and holes.

`seen_row` turns the books seen (`ShelfBook`, shelf frame) into `Seen` items: each book
seen whole with its boundaries' confidences (perception's, `BookPose`), and a **hole** for
every stretch of board wider than a few millimetres where no book was seen, and for every
book never seen whole (an image border cut it in every view). The alignment with the
catalogue's row (`bookbot_bt.skills.support.row`) reads these.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bookbot_bt.skills.support.books import ShelfBook

#: A stretch of board this wide with no book seen is a hole (narrower: a gap between books).
HOLE_MIN_M = 0.004


@dataclass(frozen=True)
class Seen:
    """One item of the row as seen, left to right: a book seen whole, or a hole.

    Attributes:
        thickness_m: the book's measured thickness (nan for a hole).
        width_m: its extent along the board (for a hole, the hole's width).
        confidence_left, confidence_right: its boundaries' evidence in [0, 1] (BookPose).
        y_left_m, y_right_m: where it lies along the board (shelf y; nan: not given).
    """

    thickness_m: float
    width_m: float
    confidence_left: float = 1.0
    confidence_right: float = 1.0
    y_left_m: float = math.nan
    y_right_m: float = math.nan

    @property
    def hole(self) -> bool:
        return not math.isfinite(self.thickness_m)


def book(thickness_m: float, confidence_left: float = 1.0, confidence_right: float = 1.0) -> Seen:
    """A seen book (its width taken as its thickness)."""
    return Seen(thickness_m, thickness_m, confidence_left, confidence_right)


def hole(width_m: float, y_left_m: float = math.nan) -> Seen:
    """A stretch of board with no book seen (from shelf y ``y_left_m``, when given)."""
    return Seen(math.nan, width_m, 0.0, 0.0, y_left_m, y_left_m - width_m)


def boundaries(seen: Sequence[Seen]) -> list[float]:
    """The confidence of the boundary between each item and the next, ``seen`` read left
    to right: the weaker of the two books' edges there, or, beside a hole, the edge of the
    book that faces it (a hole has no edges of its own)."""
    out = []
    for a, b in itertools.pairwise(seen):
        if a.hole and b.hole:
            out.append(0.0)
        elif a.hole:
            out.append(b.confidence_left)
        elif b.hole:
            out.append(a.confidence_right)
        else:
            out.append(min(a.confidence_right, b.confidence_left))
    return out


def seen_row(
    books: Sequence[ShelfBook], hole_min_m: float = HOLE_MIN_M
) -> tuple[list[Seen], list[ShelfBook | None]]:
    """The books seen (left to right) as a row with the holes between them, and the book
    of each item (None for a hole). A book never seen whole is a hole of its visible
    width (its thickness is unknown)."""
    items: list[Seen] = []
    owners: list[ShelfBook | None] = []
    ordered = sorted(books, key=lambda b: -b.y_center_m)
    for i, b in enumerate(ordered):
        if i > 0:
            gap_m = ordered[i - 1].y_right_m - b.y_left_m
            if gap_m >= hole_min_m:
                items.append(hole(gap_m, ordered[i - 1].y_right_m))
                owners.append(None)
        if b.partial:
            items.append(hole(b.width_m, b.y_left_m))
            owners.append(None)
        else:
            pose = b.pose
            items.append(
                Seen(
                    b.thickness_m,
                    b.width_m,
                    pose.confidence_left,
                    pose.confidence_right,
                    b.y_left_m,
                    b.y_right_m,
                )
            )
            owners.append(b)
    return items, owners
