"""Ghosts of a clipped stripe: where two reflections both saturate, the brighter one wins.

A ghost is a secondary reflection of the laser sheet (off the lens, the cover window or a
glossy neighbour): a displaced copy of the stripe, weaker than the stripe it copies. Where
the stripe is weak enough to stay unsaturated the summed profile's maximum tells them apart
(:mod:`bookbot_bt.perception.stripe`); on a white cover under a strong laser both clip at
full scale, their summed profiles tie, and the track takes one or the other column by
column, breaking the face into pieces at two depths. A clipped profile still shows its
strength in its width: a profile of the same shape that is brighter stays above full scale
over more rows, and its unsaturated neighbours reach closer to full scale. So where a
column's chosen row lies in one of two clipped runs that both hold the laser's light, the
run whose width (its saturated rows plus the share of full scale its two neighbours reach,
as :mod:`bookbot_bt.perception.saturated` refines its ends) is the larger, on average over
neighbouring columns (the ghost's displacement keeps its direction along the stripe), is
the stripe. A ghost so close that the stripe's own flank widens its run (within about two
stripe widths) cannot be told apart this way. The stripe runs this step only with the
laser-off frame: without it, a cover burnt out by the room's light clips as wide as the
stripe and nothing tells it from the laser's light.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.order_stats import clamp
from bookbot_bt.perception.saturated import FULL_SCALE, SAT_REACH, SAT_RUN

#: The other clipped run wins when it is this many rows wider than the chosen one, on
#: average over SMOOTH_COLS neighbouring columns.
WIDER_ROWS = 0.25
SMOOTH_COLS = 9
#: No stripe's clipped run is longer (the clipped centres search SAT_REACH either side).
MAX_RUN = 2 * SAT_REACH + 1
#: A run is the laser's only where the laser adds this much to the laser-off frame at its
#: middle (a cover burnt out without the laser is no stripe, however wide).
MIN_SIGNAL = 20


def brighter_clipped(
    laser: NDArray[np.uint8],
    signal: NDArray[Any],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
) -> NDArray[np.intp]:
    """``rows`` (the stripe's chosen row per column of ``cols``, neighbours in the image)
    with each column whose row lies in one of two clipped runs moved to the brighter run.
    ``signal`` is what the laser adds (the laser frame minus the laser-off frame, or the
    laser frame without one): a candidate run must hold MIN_SIGNAL of it at its middle and
    be at most MAX_RUN rows long. Of a column's two widest runs, the upper one's width
    minus the lower one's is averaged over the SMOOTH_COLS neighbouring columns that have
    two runs too (a ghost's displacement keeps its direction along the stripe, and one
    column's width is noisy by a few tenths of a row); the upper run wins when that mean
    reaches WIDER_ROWS, the lower one when it reaches -WIDER_ROWS. The runs of each column
    in one compiled pass (:func:`bookbot_bt.perception.kernels.stripe.clipped_pairs_kernel`)."""
    from bookbot_bt.perception.kernels.stripe import clipped_pairs_kernel

    height = laser.shape[0]
    rows = np.asarray(rows, np.intp)
    pair, diff, runs = clipped_pairs_kernel(
        np.ascontiguousarray(laser, np.uint8),
        np.ascontiguousarray(signal),
        np.ascontiguousarray(rows, np.int64),
        np.ascontiguousarray(cols, np.int64),
        FULL_SCALE,
        SAT_RUN,
        MAX_RUN,
        MIN_SIGNAL,
    )
    where = np.nonzero(pair)[0]
    if not len(where):
        return rows
    at = clamp(rows[where], 0, height - 1)
    have = np.isfinite(diff)
    kernel = np.ones(SMOOTH_COLS)
    total = np.convolve(np.where(have, diff, 0.0), kernel, mode="same")
    count = np.convolve(have.astype(np.float64), kernel, mode="same")
    mean = (total / np.maximum(count, 1.0))[where]
    upper, lower = runs[where, :3], runs[where, 3:]
    in_upper = (upper[:, 0] <= at) & (at <= upper[:, 1])
    in_lower = (lower[:, 0] <= at) & (at <= lower[:, 1])
    out: NDArray[np.intp] = rows.copy()
    to_upper = in_lower & (mean >= WIDER_ROWS)
    to_lower = in_upper & (mean <= -WIDER_ROWS)
    out[where[to_upper]] = upper[to_upper, 2]
    out[where[to_lower]] = lower[to_lower, 2]
    return out
