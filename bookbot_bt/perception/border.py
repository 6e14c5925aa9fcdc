"""Books near the image border: is a stripe's end there the book's edge, or a cut?

The stripe often fades in the frame's corners (vignetting, the laser's fall-off), so a
stripe that ends within a few pixels of the border may go on, unseen, on the same book:
such a book is ``partial``. Its end is the book's own edge when the laser-off frame shows
that edge there, in the distorted frame (the rectified frame of the same size crops the
border columns that barrel distortion pulls outward, so the edge lines of
:mod:`edges` do not reach them): the cover on the inside and whatever lies beyond (a gap,
a neighbour, the shelf's side) differ by a step of one sign in the rows above and below
the stripe, along the book's lean, and the stripe itself keeps its contrast to its end
(a fade thins out instead).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Rows sampled above and below the stripe (the nearest ones skipped: the laser's glow).
ROWS_NEAR = 8
ROWS_FAR = 48
#: Rows needed on each side of the stripe, or on one side where a leaning edge leaves
#: the frame on the other.
MIN_ROWS = 10
ONE_SIDE_ROWS = 2 * MIN_ROWS
#: Columns of the cover and of what lies beyond, each side of the edge (px).
SIDE_PX = (1.5, 4.5)
#: The step that shows the edge: grey levels, and the share of rows that agree in sign.
MIN_STEP_GREY = 6.0
MIN_AGREE = 0.8
#: The stripe's last columns keep this share of its median contrast on the face.
ABRUPT_SHARE = 0.6
END_COLS = 3


def edge_step(frame: NDArray[np.uint8], col: float, row: float, slope: float, inside: int) -> float:
    """The laser-off frame's step across a book's edge at distorted ``col`` (the edge's
    crossing of the stripe at ``row``), the cover's side being ``inside`` (+1: the book
    lies to the right of the edge, -1: to the left): the median over the rows above and
    below the stripe of the cover's mean minus the mean beyond, along the lean
    (``slope``: d col / d row), or 0 where the rows above and below do not agree in sign
    (a letter, a print) or the sides are not in the frame."""
    h, w = frame.shape
    offsets = np.concatenate(
        [np.arange(-ROWS_FAR, -ROWS_NEAR + 1), np.arange(ROWS_NEAR, ROWS_FAR + 1)]
    )
    rows = np.round(row + offsets).astype(np.intp)
    keep = (rows >= 0) & (rows < h)
    rows, offsets = rows[keep], offsets[keep]
    centre = col + slope * offsets
    near, far = SIDE_PX
    steps = np.full(len(rows), np.nan)
    for k, (r, c) in enumerate(zip(rows, centre, strict=True)):
        cover = np.arange(round(c + inside * near), round(c + inside * far) + inside, inside)
        beyond = np.arange(round(c - inside * near), round(c - inside * far) - inside, -inside)
        cover, beyond = cover[(cover >= 0) & (cover < w)], beyond[(beyond >= 0) & (beyond < w)]
        if len(cover) >= 2 and len(beyond) >= 2:
            steps[k] = float(frame[r, cover].mean()) - float(frame[r, beyond].mean())
    upper, lower = steps[offsets < 0], steps[offsets > 0]
    upper, lower = upper[np.isfinite(upper)], lower[np.isfinite(lower)]
    sides = [side for side in (upper, lower) if len(side) >= MIN_ROWS]
    # a leaning edge near the border leaves the frame on one side of the stripe: the other
    # side alone shows it, over ONE_SIDE_ROWS rows
    if not sides or (len(sides) == 1 and len(sides[0]) < ONE_SIDE_ROWS):
        return 0.0
    both = np.concatenate(sides)
    step = float(np.median(both))
    agree = float(np.mean(np.sign(both) == np.sign(step)))
    if len({float(np.sign(np.median(side))) for side in sides}) > 1 or agree < MIN_AGREE:
        return 0.0
    return step


def abrupt_end(contrast: FloatArray, at_start: bool) -> bool:
    """Whether a face's stripe (its columns' contrast, in image order) keeps
    ABRUPT_SHARE of its median contrast over its last END_COLS columns at that end."""
    if len(contrast) < 2 * END_COLS:
        return False
    end = contrast[:END_COLS] if at_start else contrast[-END_COLS:]
    return bool(np.mean(end) >= ABRUPT_SHARE * float(np.median(contrast)))


def edge_seen(
    frame: NDArray[np.uint8],
    col: float,
    row: float,
    slope: float,
    inside: int,
    contrast: FloatArray,
) -> bool:
    """A stripe's end near the border is the book's edge: the stripe ends abruptly there
    (``contrast`` of the face's columns, in image order) and the laser-off frame shows a
    step of MIN_STEP_GREY across the edge in the rows above and below the stripe."""
    if not abrupt_end(contrast, at_start=inside > 0):
        return False
    return abs(edge_step(frame, col, row, slope, inside)) >= MIN_STEP_GREY
