"""Registering a new view on the books already seen, before merging it.

Each view is put in the shelf frame with the arm's encoders, which do not see the hand's
wavering (docs/skills.md, "Where the fingers go"): two views taken seconds apart see the
same books displaced by the difference of two displacements, up to about 10 mm. Merged
as they come, a thin book seen 6 mm apart in two views is two books, and a row of such
doubles fits no catalogue. So a new view is first moved onto the books listed by the
shift most of its books agree on (`view_shift`): the mode of the differences between the
centres of books of about the same thickness, refined by their median.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bookbot_bt.skills.support.books import ShelfBook, shifted

#: Largest shift between two views looked for (m): twice the wavering, and some.
MAX_SHIFT_M = 0.015
#: Two pairs agree on a shift within this (m).
AGREE_M = 0.0015
#: Books of a pair differ in thickness by at most this (m).
THICKNESS_M = 0.003
#: Pairs needed to move a view (one pair may be two look-alikes).
MIN_PAIRS = 2


def view_shift(listed: Sequence[ShelfBook], new: Sequence[ShelfBook]) -> float:
    """The shift along the board (m) that moves the books of ``new`` (one view) onto those
    ``listed``: the shift most pairs of books seen whole in both, of about one thickness,
    agree on (the smaller among equals), then the median of those; 0 when fewer than
    ``MIN_PAIRS`` pairs agree."""
    pairs = [
        b.y_center_m - o.y_center_m
        for b in listed
        if not b.partial
        for o in new
        if not o.partial
        and abs(b.thickness_m - o.thickness_m) <= THICKNESS_M
        and abs(b.y_center_m - o.y_center_m) <= MAX_SHIFT_M
    ]
    if not pairs:
        return 0.0
    diffs = np.asarray(pairs)

    def support(d: float) -> int:
        return int(np.count_nonzero(np.abs(diffs - d) <= AGREE_M))

    best = max(pairs, key=lambda d: (support(d), -abs(d)))
    inliers = diffs[np.abs(diffs - best) <= AGREE_M]
    if len(inliers) < MIN_PAIRS:
        return 0.0
    return float(np.median(inliers))


def registered(listed: Sequence[ShelfBook], new: Sequence[ShelfBook]) -> tuple[ShelfBook, ...]:
    """The books of ``new`` (one view) moved by `view_shift` onto ``listed``."""
    dy = view_shift(listed, new)
    if dy == 0.0:
        return tuple(new)
    return tuple(shifted(book, dy) for book in new)
