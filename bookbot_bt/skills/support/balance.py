"""How much book left the shelf: the thickness balance of the row around the target.

The fingers measure the book they squeeze; a second book stuck to its cover comes out
unmeasured (a stack). The shelf shows it: the books around the target, seen just before
the extraction, held so much thickness between their outer edges; seen again after it,
they hold that less what left. Thicknesses are summed, not spans or counts, because that
is what survives the ways a shelf and a camera change a row:

- a neighbour that loses its prop leans or falls into the gap: it is seen elsewhere in
  the window, leaning, and its thickness (width times the cosine of its lean) is the same;
- a spine split in two by its decoration, or two touching spines seen as one, sum to the
  same thickness;
- a finger that pushed a neighbour aside moves it within the window, which reaches
  ``REACH_M`` beyond the outer books (each book counts by the share of its span in it).

So the thickness that left is the sum before less the sum after; less the width the
fingers hold, it is what came out unheld, and more than ``share`` of the thinner
neighbour's thickness (at least ``least_m``) is a second book. Only the part of the shelf
both views take in counts, and slivers thinner than ``SLIVER_M`` (a seam found in a spine's
decoration) do not. A book cut by an image's border counts by the share of its seen span in
the window, in either view (the cut lies outside the window, which both views take in):
left out of the earlier view, a book beyond the window's outer books that the later view
saw whole would weigh as having come back, hiding a stack (measured on `paper` seed 7014:
a 34 mm book cut by the close look's border and seen whole after balanced away the 13.5 mm
book stuck to the target). The two views, taken seconds
apart by a wavering hand, are registered by the median shift of the books that match (the
target's nearest neighbours left out: they are the ones that move, unless no other book
matches, as when the close look saw only them whole), and are not compared unless at
least ``MIN_ANCHORS`` books match (a later view that did not find the row again is no
evidence).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bookbot_bt.skills.support.books import ShelfBook, View

#: Blackboard key of the books the close look saw cut by its image's border (`balance`'s
#: ``cut``), beside the whole ones on ``/target/around``.
CUT_KEY = "/target/around_cut"
#: The later view's span is taken this much narrower on each side (m): a book counts as
#: gone only where that view takes in its whole place, whatever the hand's wavering.
LATER_MARGIN_M = 0.01
#: ... and the earlier view's this much (m): a book it saw whole lies within it, and its
#: cut books' seen edges come within a few millimetres of its border (with the later
#: view's margin on both, as before, a neighbour the close look saw whole within 10 mm of
#: its border was left out of the window; on `paper` seed 7025 the stack that passed was
#: cut off by the later view's own margin, which this does not change).
EARLIER_MARGIN_M = 0.003
#: Books counted on each side of the target.
SIDE_BOOKS = 2
#: Books the two views must both find (away from the target) to be compared at all.
MIN_ANCHORS = 1
#: A "book" thinner than this is a seam in a spine's decoration, not weighed (m; the
#: thinnest books shelved are about 8 mm).
SLIVER_M = 0.005
#: The window reaches this far beyond its outer books (a finger pushes a neighbour aside
#: by up to about this much); a book counts by the share of its span within the window (m).
REACH_M = 0.012


@dataclass(frozen=True)
class Balance:
    """The thickness balance of the window around the target.

    Attributes:
        before_m, after_m: the thickness seen in the window before and after (m).
        held_m: the width the fingers hold.
        unheld_m: what left the window beyond that (m; about 0 when one book came out).
        partner_m: the thinner of the target's two neighbours in the window (m).
        books: how many books the window held before (the target's included).
    """

    before_m: float
    after_m: float
    held_m: float
    unheld_m: float
    partner_m: float
    books: int

    def stack(self, share: float, least_m: float) -> bool:
        """Whether a second book left with the target."""
        if self.books < 2:
            return False
        return self.unheld_m > max(share * self.partner_m, least_m)


def visible_m(view: View, depth_m: float, fx: float, width_px: int) -> tuple[float, float]:
    """The span of shelf y a view takes in at ``depth_m`` from the camera (low, high)."""
    half = depth_m * (0.5 * width_px) / fx
    ends = [view.T_shelf_camera @ np.array([depth_m, side * half, 0.0, 1.0]) for side in (-1, 1)]
    ys = sorted(float(p[1]) for p in ends)
    return ys[0], ys[1]


def common_span(
    earlier: View, later: View, depth_m: float, fx: float, width_px: int
) -> tuple[float, float]:
    """The span of shelf y the balance may weigh (low, high): what both views take in at
    ``depth_m``, the later one's less ``LATER_MARGIN_M`` and the earlier one's less
    ``EARLIER_MARGIN_M`` on each side."""
    a = visible_m(earlier, depth_m, fx, width_px)
    b = visible_m(later, depth_m, fx, width_px)
    return (
        max(a[0] + EARLIER_MARGIN_M, b[0] + LATER_MARGIN_M),
        min(a[1] - EARLIER_MARGIN_M, b[1] - LATER_MARGIN_M),
    )


def shift_m(
    before: Sequence[ShelfBook], after: Sequence[ShelfBook], skip: set[int]
) -> tuple[float, int]:
    """The median shift of the later view against the earlier (m), from the books of about
    the same thickness within 20 mm of where they stood (those at ``skip`` left out), and
    how many books it rests on."""
    moves = []
    for i, pre in enumerate(before):
        if i in skip:
            continue
        near = [
            p
            for p in after
            if abs(p.thickness_m - pre.thickness_m) <= 0.003 + 0.05 * pre.thickness_m
            and abs(p.y_center_m - pre.y_center_m) < 0.02
        ]
        if near:
            nearest = min(near, key=lambda p: abs(p.y_center_m - pre.y_center_m))
            moves.append(nearest.y_center_m - pre.y_center_m)
    return (float(np.median(moves)) if moves else 0.0), len(moves)


def balance(
    before: Sequence[ShelfBook],
    after: Sequence[ShelfBook],
    target: ShelfBook,
    held_m: float,
    seen: tuple[float, float],
    cut: Sequence[ShelfBook] = (),
) -> Balance | None:
    """The balance of the window around ``target`` (None when the views share too little).

    ``before``: the books seen whole around the target before the extraction; ``after``:
    the books seen at its place after it; ``seen``: the span of shelf y both views take
    in (the window's books must lie wholly within it); ``cut``: the books the earlier view
    saw cut by its image's border (weighed by their seen span's share of the window).
    """
    rows = sorted(
        (b for b in before if not b.partial and b.thickness_m >= SLIVER_M),
        key=lambda b: -b.y_center_m,
    )
    if not rows:
        return None
    t = min(range(len(rows)), key=lambda i: abs(rows[i].y_center_m - target.y_center_m))
    low, high = seen

    def inside(book: ShelfBook) -> bool:
        return low <= book.y_right_m and book.y_left_m <= high

    window = [rows[t]]
    partners = []
    for step in (-1, 1):
        for k in range(1, SIDE_BOOKS + 1):
            i = t + step * k
            if not 0 <= i < len(rows) or not inside(rows[i]):
                break
            window.append(rows[i])
            if k == 1:
                partners.append(rows[i].thickness_m)
    if not partners:
        return None
    later = [b for b in after if not b.partial]
    offset, anchors = shift_m(rows, later, {t - 1, t, t + 1})
    if anchors < MIN_ANCHORS:
        # no book beyond the target's neighbours found again (the close look saw only them
        # whole, or the later look lost the rest): register by them, as a last resort; the
        # books the later look does not see weigh as gone, so a lost view errs toward a
        # stack (a retry), never toward passing one (measured on `paper` seeds 7001, 7019,
        # 7028: true picks that gave no evidence before now weigh and pass)
        offset, anchors = shift_m(rows, later, {t})
    if anchors < MIN_ANCHORS:
        return None  # the later view did not find the row again: no evidence either way
    w_low = max(min(b.y_right_m for b in window) - REACH_M, low)
    w_high = min(max(b.y_left_m for b in window) + REACH_M, high)

    def share_m(book: ShelfBook, shift: float) -> float:
        """The thickness of ``book`` within the window, by the share of its span in it."""
        inside_m = min(book.y_left_m - shift, w_high) - max(book.y_right_m - shift, w_low)
        return book.thickness_m * max(0.0, inside_m) / max(book.width_m, 1e-6)

    def weighed(book: ShelfBook) -> bool:
        return book.partial or book.thickness_m >= SLIVER_M

    before_m = sum(share_m(b, 0.0) for b in [*rows, *(b for b in cut if b.partial)])
    after_m = sum(share_m(b, offset) for b in after if weighed(b))
    return Balance(
        before_m=before_m,
        after_m=after_m,
        held_m=held_m,
        unheld_m=before_m - after_m - held_m,
        partner_m=min(partners),
        books=len(window),
    )
