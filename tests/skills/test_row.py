"""The catalogue's row of thicknesses tells the target from its look-alikes."""

from __future__ import annotations

import numpy as np

from bookbot_bt.skills.support.row import align, anchor_costs

MM = 1e-3


def _best(costs: list[float]) -> int:
    return int(np.argmin(costs))


def test_the_row_singles_out_the_target_among_books_of_its_thickness() -> None:
    # two 20 mm books in view; only the second has the catalogue's neighbours
    seen = [m * MM for m in (31.0, 20.2, 44.0, 12.0, 26.0, 19.6, 38.5, 9.0)]
    row = [m * MM for m in (12.5, 25.0, 20.0, 39.0, 8.0)]
    costs = anchor_costs(seen, row, 2)
    assert _best(costs) == 5
    assert costs[1] - costs[5] > 4.0


def test_a_book_missing_or_unlisted_and_a_missed_seam_are_tolerated() -> None:
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(40):
        board = list(rng.uniform(8, 60, size=30))
        k = 15
        row = [t + rng.uniform(-2, 2) for t in board[k - 3 : k + 4]]
        seen = list(board[k - 6 : k + 7])
        seen = [t + rng.normal(0, 1.0) for t in seen]
        del seen[4]  # a neighbour the catalogue lists is not on the board
        seen.insert(8, float(rng.uniform(8, 60)))  # an unlisted book right of the target
        seen[9:11] = [seen[9] + seen[10]]  # two books seen as one
        # the target is seen[5] (one book removed before it)
        hits += _best(anchor_costs([t * MM for t in seen], [t * MM for t in row], 3)) == 5
    assert hits >= 36


def test_an_alignment_may_run_past_the_view_for_free_but_pays_for_mismatches() -> None:
    row = [10 * MM, 30 * MM, 50 * MM]
    assert align(row, []) == 0.0
    assert align(row, [10 * MM, 30 * MM, 50 * MM]) < align(row, [50 * MM, 10 * MM, 30 * MM])
