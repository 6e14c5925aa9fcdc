"""Which book seen is the catalogue's: aligning the row of thicknesses along a board.

A library shelves by call number, so its catalogue knows the target's neighbours in order
and their thicknesses (each to a few millimetres). One thickness does not single a book
out: on a full board another book of the same thickness stands within the catalogue's
+-0.15 m window more often than not. The sequence of thicknesses around it does.

The books seen are a sequence of `Seen` items, left to right (`seen_row`): the books seen
whole, each with the confidence of its two boundaries (perception's, `BookPose`), and the
**holes** between them, stretches of the board wider than a few millimetres where no book
was seen (empty board, or a book perception lost: a faint stripe, a spine pushed back out
of the laser's line). `candidates` aligns the catalogue's row with that sequence once for
every way a seen book can be the target, and prices each alignment as a sum of negative
log-likelihood ratios, so that every pair that fits is evidence (``0.5 (d / sigma)^2``,
capped, less ``MATCH_BONUS``: the log of how much likelier a difference d is for the same
book than for any book of the shelf's spread), with the errors a shelf and a camera make:

- a listed book not on the board (a reader took it), or a book on the board the list does
  not have (misshelved): ``GAP_COST`` each;
- a listed book in a hole wide enough for it (seen by nobody, but there is room):
  ``HIDDEN_COST``; an empty hole costs nothing;
- two listed books seen as one (a seam the camera missed): ``MERGE_COST`` plus the sums'
  mismatch;
- one book seen as up to ``SPAN_ITEMS`` items (a seam found in a spine's decoration, or
  its two edges with a hole between them where the stripe faded): for each false boundary
  ``SPLIT_COST`` plus ``SPLIT_PER_CONFIDENCE`` times its confidence, plus the mismatch of
  the whole span (a strong gap is almost never inside a book, a faint seam may be);
- the row running past what was seen (the views' end, a book cut by the image border)
  costs nothing, nor do seen books beyond the row's end.

The target itself may be a seen book, the part of a seen book that holds it and a
neighbour (`Candidate.part` "left"/"right": the skill re-splits it at the catalogue's
thickness), two or three seen items that are one, or (with ``hidden``) unseen in a hole
wide enough for it (part "hidden": no book to take, but a fit every book seen must beat).
Each side is a small dynamic programme outward
from the target (Needleman-Wunsch with free end gaps), O(row x seen) per candidate. What
the sides contribute (`Candidate.sides`) is the evidence beyond the target's own thickness:
a fit that rests on that alone is no fit (`bookbot_bt.skills.support.row_choice`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from bookbot_bt.skills.support.row_seen import HOLE_MIN_M as HOLE_MIN_M
from bookbot_bt.skills.support.row_seen import Seen as Seen
from bookbot_bt.skills.support.row_seen import book as book
from bookbot_bt.skills.support.row_seen import boundaries
from bookbot_bt.skills.support.row_seen import hole as hole
from bookbot_bt.skills.support.row_seen import seen_row as seen_row

#: Blackboard key of the catalogue's row around the target (thicknesses left to right, m).
ROW_KEY = "/target/row_m"
#: Blackboard key of the target's place in that row.
ROW_INDEX_KEY = "/target/row_index"

#: Blackboard key of the books seen whole around the target just before the extraction
#: (ShelfBook, left to right), for comparing with what stands there after it.
AROUND_KEY = "/target/around"

#: Spread of the difference between a catalogue thickness and a camera measurement, m
#: (the catalogue's +-2 mm, uniform, and the camera's ~1.5 mm).
SIGMA_M = 0.002
#: Largest cost of one thickness mismatch (beyond about 3 sigma all are equally wrong).
MISMATCH_CAP = 4.5
#: What a fitting pair is worth: log(spread of thicknesses / (sqrt(2 pi) sigma)), about
#: log(40 mm / 5 mm).
MATCH_BONUS = 2.0
#: Cost of a listed book missing from the board, or an unlisted book on it.
GAP_COST = 2.5
#: Cost of a listed book standing unseen in a hole wide enough for it.
HIDDEN_COST = 0.7
#: Cost of two books seen as one, on top of the sum's mismatch.
MERGE_COST = 1.5
#: Cost of one book seen as two: this plus SPLIT_PER_CONFIDENCE times the confidence of the
#: false boundary, on top of the sum's mismatch.
SPLIT_COST = 0.0
SPLIT_PER_CONFIDENCE = 3.0
#: One book may be seen as up to this many items in a row: pieces of its spine, and holes
#: between them where the stripe faded (a book of 59 mm seen as 4 mm, a 44 mm hole, 4 mm).
SPAN_ITEMS = 3
#: A hole wider than this is never inside one book seen in pieces.
HOLE_IN_BOOK_M = 0.06
#: A listed book fits a hole this much narrower than itself (edges placed a little inside).
HOLE_SLACK_M = 0.004
#: At most this many listed books stand unseen in one hole.
HIDDEN_MAX = 3
#: An alignment reads at most this many seen items per listed book (plus SEEN_EXTRA) on
#: a side: past them every listed book would be gone or unlisted ones in the way.
SEEN_PER_LISTED = 3
SEEN_EXTRA = 3
#: The common offsets tried between the thicknesses seen in a scan and the catalogue's, m:
#: perception reads rounded spines a little thin from farther off (a few millimetres at
#: 0.32 m, measured on the hard suite), the same for every book of a scan.
OFFSETS_M = (-0.004, -0.003, -0.002, -0.001, 0.0, 0.001)


@dataclass(frozen=True)
class Candidate:
    """One way the catalogue's target maps onto the seen row.

    Attributes:
        first, last: the seen items that hold the target (equal unless one book was seen
            as two).
        part: "whole"; "left" or "right" when item ``first`` is the target and a listed
            neighbour seen as one, the target being its left (right) part.
        cost: the whole alignment's cost (lower is better; negative is evidence).
        sides: what the neighbours contribute to it (the target's own term left out).
    """

    first: int
    last: int
    part: str
    cost: float
    sides: float


def mismatch(seen_m: float, listed_m: float, sigma_m: float = SIGMA_M) -> float:
    """The cost of taking a book seen ``seen_m`` thick for one listed ``listed_m`` thick."""
    if not math.isfinite(seen_m):
        return 0.0  # no measurement: no evidence either way
    return min(0.5 * ((seen_m - listed_m) / sigma_m) ** 2, MISMATCH_CAP) - MATCH_BONUS


def split_cost(confidence: float) -> float:
    """The cost of a seen boundary being false (a book seen as two)."""
    return SPLIT_COST + SPLIT_PER_CONFIDENCE * min(max(confidence, 0.0), 1.0)


def spans(
    seen: Sequence[Seen], joins: Sequence[float], j: int, items: int = SPAN_ITEMS
) -> list[tuple[int, float, float]]:
    """One book seen as the items ``j`` to ``j + k`` (k = 1 .. items - 1, the last a
    book): pieces of one spine with false boundaries between them, or with a hole where
    the stripe faded in its middle. For each k where such a run ends: k, the thickness of
    the whole (the pieces' own and the holes' widths at the first piece's lean) and the
    cost of its false boundaries (`split_cost` of each; ``joins``: the boundaries'
    confidences, `boundaries`, in the order of ``seen``)."""
    first = seen[j]
    if first.hole or first.width_m <= 0.0:
        return []
    cos = first.thickness_m / first.width_m
    out: list[tuple[int, float, float]] = []
    thickness = first.thickness_m
    false_cost = 0.0
    for k in range(1, items):
        if j + k >= len(seen):
            break
        item = seen[j + k]
        false_cost += split_cost(joins[j + k - 1])
        thickness += item.width_m * cos if item.hole else item.thickness_m
        if item.hole and item.width_m > HOLE_IN_BOOK_M:
            break
        if not item.hole:
            out.append((k, thickness, false_cost))
    return out


def align(
    listed: Sequence[float],
    seen: Sequence[Seen],
    joins: Sequence[float] | None = None,
    sigma_m: float = SIGMA_M,
    offset_m: float = 0.0,
) -> float:
    """Least cost of aligning ``listed`` with ``seen``, both read outward from the target
    (the first of each is nearest it); either may end early for free. ``joins[j]`` is the
    confidence of the boundary between ``seen[j]`` and ``seen[j + 1]`` (default: from the
    items' own confidences, ``seen`` read left to right). Every book is taken as seen
    ``offset_m`` thicker than it is."""
    n = len(listed)
    seen = seen[: SEEN_PER_LISTED * n + SEEN_EXTRA]  # beyond: every listed book is gone
    m = len(seen)
    if joins is None:
        joins = boundaries(seen)
    inf = math.inf
    cost = [[inf] * (m + 1) for _ in range(n + 1)]
    cost[0][0] = 0.0
    best = inf

    def relax(i: int, j: int, value: float) -> None:
        if value < cost[i][j]:
            cost[i][j] = value

    for i in range(n + 1):
        for j in range(m + 1):
            here = cost[i][j]
            if here == inf:
                continue
            if i == n or j == m:
                best = min(best, here)  # one side ran out: the rest is unseen or unlisted
                if i == n and j == m:
                    continue
            if i < n:
                relax(i + 1, j, here + GAP_COST)  # listed, not on the board
            if j == m:
                continue
            item = seen[j]
            if item.hole:
                relax(i, j + 1, here)  # empty board
                room, k = item.width_m + HOLE_SLACK_M, 0
                while i + k < n and k < HIDDEN_MAX and room >= listed[i + k]:
                    room -= listed[i + k]
                    k += 1
                    relax(i + k, j + 1, here + k * HIDDEN_COST)
                continue
            relax(i, j + 1, here + GAP_COST)  # on the board, not listed
            t = item.thickness_m - offset_m
            if i < n:
                relax(i + 1, j + 1, here + mismatch(t, listed[i], sigma_m))
            if i + 1 < n:
                step = MERGE_COST + mismatch(t, listed[i] + listed[i + 1], sigma_m)
                relax(i + 2, j + 1, here + step)
            if i < n:
                for k, span, false_cost in spans(seen, joins, j):
                    step = false_cost + mismatch(span - offset_m, listed[i], sigma_m)
                    relax(i + 1, j + k + 1, here + step)
    return best


def candidates(
    seen: Sequence[Seen],
    row_m: Sequence[float],
    row_index: int,
    sigma_m: float = SIGMA_M,
    anchors: Sequence[int] | None = None,
    offsets_m: Sequence[float] = OFFSETS_M,
    hidden: Sequence[int] = (),
) -> list[Candidate]:
    """Every way the catalogue's target (``row_m[row_index]``) maps onto a seen book (or
    a part of one, or two seen as one) at the items ``anchors`` (default: every book),
    or stands unseen in one of the holes ``hidden`` (part "hidden", with as many of its
    listed neighbours as the hole has room for), with the cost of the best alignment of
    the rest of the row around it, at the common reading offset of ``offsets_m`` that
    fits it best."""
    if not 0 <= row_index < len(row_m):
        raise ValueError(f"row_index {row_index} outside a row of {len(row_m)}")
    best: dict[tuple[int, int, str], Candidate] = {}
    for offset in offsets_m:
        found = _candidates(seen, row_m, row_index, sigma_m, anchors, offset)
        found += _hidden(seen, row_m, row_index, sigma_m, hidden, offset)
        for c in found:
            key = (c.first, c.last, c.part)
            if key not in best or c.cost < best[key].cost:
                best[key] = c
    return list(best.values())


def _candidates(
    seen: Sequence[Seen],
    row_m: Sequence[float],
    row_index: int,
    sigma_m: float,
    anchors: Sequence[int] | None,
    offset_m: float,
) -> list[Candidate]:
    target = row_m[row_index]
    left_listed = list(reversed(row_m[:row_index]))
    right_listed = list(row_m[row_index + 1 :])
    m = len(seen)
    joins = boundaries(seen)  # left to right

    def sides(first: int, last: int, skip_left: int, skip_right: int) -> float:
        left = align(
            left_listed[skip_left:],
            list(reversed(seen[:first])),
            list(reversed(joins[: max(first - 1, 0)])),
            sigma_m,
            offset_m,
        )
        right = align(
            right_listed[skip_right:], list(seen[last + 1 :]), joins[last + 1 :], sigma_m, offset_m
        )
        return left + right

    out: list[Candidate] = []
    for a in range(m) if anchors is None else anchors:
        item = seen[a]
        if item.hole:
            continue
        t = item.thickness_m - offset_m
        own = mismatch(t, target, sigma_m)
        out.append(Candidate(a, a, "whole", own + (s := sides(a, a, 0, 0)), s))
        if left_listed:  # the target and its left neighbour seen as one: the right part
            own = MERGE_COST + mismatch(t, target + left_listed[0], sigma_m)
            out.append(Candidate(a, a, "right", own + (s := sides(a, a, 1, 0)), s))
        if right_listed:
            own = MERGE_COST + mismatch(t, target + right_listed[0], sigma_m)
            out.append(Candidate(a, a, "left", own + (s := sides(a, a, 0, 1)), s))
        for k, span, false_cost in spans(seen, joins, a):
            own = false_cost + mismatch(span - offset_m, target, sigma_m)
            out.append(Candidate(a, a + k, "whole", own + (s := sides(a, a + k, 0, 0)), s))
    return out


def _hidden(
    seen: Sequence[Seen],
    row_m: Sequence[float],
    row_index: int,
    sigma_m: float,
    holes: Sequence[int],
    offset_m: float,
) -> list[Candidate]:
    """The target unseen in each hole of ``holes`` wide enough for it, together with
    the nearest of its listed neighbours on either side that the hole also has room for
    (``HIDDEN_COST`` each, the target's too), the rest of the row aligned outward."""
    target = row_m[row_index]
    left_listed = list(reversed(row_m[:row_index]))
    right_listed = list(row_m[row_index + 1 :])
    joins = boundaries(seen)
    out: list[Candidate] = []
    for a in holes:
        item = seen[a]
        room = item.width_m + HOLE_SLACK_M - target
        if not item.hole or room < 0.0:
            continue
        best = math.inf
        best_sides = math.inf
        for kl in range(min(HIDDEN_MAX, len(left_listed)) + 1):
            taken_l = sum(left_listed[:kl])
            if taken_l > room:
                break
            left = align(
                left_listed[kl:],
                list(reversed(seen[:a])),
                list(reversed(joins[: max(a - 1, 0)])),
                sigma_m,
                offset_m,
            )
            for kr in range(min(HIDDEN_MAX, len(right_listed)) + 1):
                if taken_l + sum(right_listed[:kr]) > room:
                    break
                right = align(
                    right_listed[kr:], list(seen[a + 1 :]), joins[a + 1 :], sigma_m, offset_m
                )
                sides = (kl + kr) * HIDDEN_COST + left + right
                if HIDDEN_COST + sides < best:
                    best, best_sides = HIDDEN_COST + sides, sides
        if math.isfinite(best):
            out.append(Candidate(a, a, "hidden", best, best_sides))
    return out


def anchor_costs(
    seen_m: Sequence[float], row_m: Sequence[float], row_index: int, sigma_m: float = SIGMA_M
) -> list[float]:
    """For every book seen (thicknesses left to right, no holes), the cost of the row
    with the catalogue's target anchored on it as a whole book."""
    items = [book(t) for t in seen_m]
    best = [math.inf] * len(items)
    for c in candidates(items, row_m, row_index, sigma_m, offsets_m=(0.0,)):
        if c.part == "whole" and c.first == c.last:
            best[c.first] = c.cost
    return best
