"""Which book seen is the catalogue's: matching the row of thicknesses along a board.

A library shelves by call number, so its catalogue knows the target's neighbours in order
and their thicknesses (each to a few millimetres). One thickness does not single a book
out: on a full board another book of the same thickness stands within the catalogue's
+-0.15 m window more often than not. The sequence of thicknesses around it does.

`anchor_costs` aligns the catalogue's row with the books seen, left to right, once for
every seen book taken as the target, and returns the cost of each: a sum of negative
log-likelihood ratios, so that every pair that fits is evidence (a pair costs
``0.5 (d / sigma)^2``, capped, less ``MATCH_BONUS``: the log of how much likelier a
difference d is for the same book than for any book of the shelf's spread), with the
errors a real shelf and a real camera make priced in:

- a listed book that is not on the board (a reader took it), or a book on the board the
  list does not have (misshelved): ``gap_cost`` each;
- two listed books seen as one (a seam the camera missed), or one seen as two (a seam
  found in a spine's decoration): ``merge_cost`` plus the mismatch of the sums;
- the row running past what was seen (the view's edge) costs nothing, nor do seen books
  beyond the row's end.

The alignment is a small dynamic programme outward from the anchor on each side
(Needleman-Wunsch with free end gaps), O(row x seen) per anchor.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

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
#: Cost of two books seen as one, or one as two, on top of the sums' mismatch.
MERGE_COST = 2.0


def mismatch(seen_m: float, listed_m: float, sigma_m: float = SIGMA_M) -> float:
    """The cost of taking a book seen ``seen_m`` thick for one listed ``listed_m`` thick."""
    if not math.isfinite(seen_m):
        return 0.0  # a book seen cut by the image's border: no evidence either way
    return min(0.5 * ((seen_m - listed_m) / sigma_m) ** 2, MISMATCH_CAP) - MATCH_BONUS


def align(listed: Sequence[float], seen: Sequence[float], sigma_m: float = SIGMA_M) -> float:
    """Least cost of aligning ``listed`` with ``seen``, both read outward from the target
    (the first of each is the target's nearest neighbour); either may end early for free."""
    n, m = len(listed), len(seen)
    inf = math.inf
    cost = [[inf] * (m + 1) for _ in range(n + 1)]
    cost[0][0] = 0.0
    best = inf
    for i in range(n + 1):
        for j in range(m + 1):
            here = cost[i][j]
            if here == inf:
                continue
            if i == n or j == m:
                best = min(best, here)  # one side ran out: the rest is unseen or unlisted
                if i == n and j == m:
                    continue
            if i < n and j < m:
                step = here + mismatch(seen[j], listed[i], sigma_m)
                cost[i + 1][j + 1] = min(cost[i + 1][j + 1], step)
            if i < n:
                cost[i + 1][j] = min(cost[i + 1][j], here + GAP_COST)
            if j < m:
                cost[i][j + 1] = min(cost[i][j + 1], here + GAP_COST)
            if i + 1 < n and j < m:
                both = listed[i] + listed[i + 1]
                step = here + MERGE_COST + mismatch(seen[j], both, sigma_m)
                cost[i + 2][j + 1] = min(cost[i + 2][j + 1], step)
            if i < n and j + 1 < m:
                step = here + MERGE_COST + mismatch(seen[j] + seen[j + 1], listed[i], sigma_m)
                cost[i + 1][j + 2] = min(cost[i + 1][j + 2], step)
    return best


def anchor_costs(
    seen_m: Sequence[float], row_m: Sequence[float], row_index: int, sigma_m: float = SIGMA_M
) -> list[float]:
    """For every book seen (thicknesses left to right), the cost of the row with the
    catalogue's target (``row_m[row_index]``) anchored on it."""
    if not 0 <= row_index < len(row_m):
        raise ValueError(f"row_index {row_index} outside a row of {len(row_m)}")
    left_listed = list(reversed(row_m[:row_index]))
    right_listed = list(row_m[row_index + 1 :])
    out = []
    for j, thickness in enumerate(seen_m):
        left_seen = list(reversed(seen_m[:j]))
        right_seen = list(seen_m[j + 1 :])
        out.append(
            mismatch(thickness, row_m[row_index], sigma_m)
            + align(left_listed, left_seen, sigma_m)
            + align(right_listed, right_seen, sigma_m)
        )
    return out
