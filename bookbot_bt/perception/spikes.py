"""Stripe columns that measure nothing: a ghost's few columns in front of the stripe, and
the faces they (or a burnt-out cover) break.

A ghost reflection of the stripe (or a speck of blooming) can win a few single columns
from the stripe where the stripe itself is weak against a bright cover: the laser adds
only a few grey levels to a cover near full scale, while the ghost lands where the cover
is darker. Such columns triangulate to points well in front of the spine on both sides of
them, over a width far narrower than any book (the thinnest are about 6 mm); they break
one spine face into pieces and are dropped. Points *behind* both neighbours are kept:
that is what a narrow gap between two books shows (the back wall through it).

Where a cover is burnt out by the room's light the stripe cannot be told from it, and
those columns are dropped too (:mod:`bookbot_bt.perception.locate`). A stretch of the
stripe lost that way is no gap between books: a gap between books is dark, never burnt
out. So two neighbouring faces whose stripe columns between them were all lost to a
burnt-out cover or to a ghost, with one depth line through both and nothing else seen
between them and no straight edge in the image at the break, are one spine
(:func:`across_lost`, used by :func:`bookbot_bt.perception.edges.join_unsupported`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face

FloatArray = NDArray[np.float64]

#: Neighbouring stripe columns closer than this in depth lie on one surface (m).
RUN_DEPTH_M = 0.003
#: A run this much nearer than both neighbouring runs' facing ends stands in front (m).
FRONT_M = 0.005
#: ... and the two neighbours agree within this (m): one surface behind the run.
FLANKS_AGREE_M = 0.003
#: A run narrower than this along y (m) is no book (the thinnest are about 6 mm).
MAX_WIDTH_M = 0.003
#: Columns missing between neighbours that still count as one run.
MAX_COL_GAP = 2
#: Faces joined across lost columns: at most this far apart, and one depth line (m).
JOIN_GAP_M = 0.03
JOIN_DEPTH_M = 0.001
#: Each side's points next to the break whose depths are compared, and the spine's
#: slope dx/dy allowed across the break (the scan's yaw).
NEAR_POINTS = 8
JOIN_SLOPE = 0.05
#: The neighbouring runs compared may lie this many columns away (columns between them
#: dropped: a burnt-out or too faint stripe), 6 mm at 0.25 m: still less than a book.
FLANK_GAP_COLS = 12


def in_front_spikes(cols: FloatArray, points: FloatArray) -> NDArray[np.bool_]:
    """Which stripe points (``cols`` increasing, ``points`` (n, 3) in C, x = depth) lie
    in a run narrower than MAX_WIDTH_M that stands FRONT_M or more in front of the runs
    on both sides of it, those two agreeing in depth within FLANKS_AGREE_M."""
    n = len(cols)
    out = np.zeros(n, bool)
    if n < 3:
        return out
    x, y = points[:, 0], points[:, 1]
    # runs: neighbouring columns at a close depth
    breaks = (np.abs(np.diff(x)) >= RUN_DEPTH_M) | (np.diff(cols) > MAX_COL_GAP + 1)
    starts = np.concatenate([[0], np.nonzero(breaks)[0] + 1])
    if len(starts) < 3:
        return out
    # every inner run at once: a, b its first and one-past-last point
    a, b = starts[1:-1], starts[2:]
    highest = np.maximum.reduceat(x, starts)[1:-1]
    left, right = x[a - 1], x[b]
    spike = (cols[a] - cols[a - 1] <= FLANK_GAP_COLS) & (cols[b] - cols[b - 1] <= FLANK_GAP_COLS)
    # (where the stripe is missing beside the run, no neighbour to compare)
    spike &= np.abs(y[a] - y[b - 1]) < MAX_WIDTH_M
    spike &= np.abs(left - right) <= FLANKS_AGREE_M
    spike &= highest <= np.minimum(left, right) - FRONT_M
    for k in np.nonzero(spike)[0]:
        out[a[k] : b[k]] = True
    return out


def across_lost(
    points: FloatArray, cols: FloatArray, left: Face, right: Face, lost: set[int]
) -> bool:
    """Whether neighbouring faces ``left`` and ``right`` (of the y-sorted ``points``, whose
    image columns are ``cols``) are one surface broken only by lost columns: every image
    column between their facing ends is in ``lost`` (a burnt-out cover's, a ghost's), no
    point lies between them, they are at most JOIN_GAP_M apart, and the depths of each
    side's NEAR_POINTS next to the break agree (a face's own line says little when it
    is a few noisy points, or when it runs on into a neighbour), up to JOIN_SLOPE across
    the break."""
    a, b = left.stop - 1, right.start
    c_a, c_b = sorted((round(float(cols[a])), round(float(cols[b]))))
    between = range(c_a + 1, c_b)
    gap = float(points[a, 1] - points[b, 1])
    if b != a + 1 or not len(between) or gap > JOIN_GAP_M:
        return False
    if not all(c in lost for c in between):
        return False
    x_a = float(np.median(points[max(left.stop - NEAR_POINTS, left.start) : left.stop, 0]))
    x_b = float(np.median(points[right.start : right.start + NEAR_POINTS, 0]))
    return abs(x_a - x_b) < JOIN_DEPTH_M + JOIN_SLOPE * gap
