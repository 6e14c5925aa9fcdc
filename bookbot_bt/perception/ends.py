"""A spine face's ends: whether each is seen to be an end, and where the image puts it.

The stripe's last point on a face is not always the book's edge: a faint stripe fades out
on a rounded edge before the edge, and the lens blur carries a sharp end's stripe past it.
These helpers of :func:`bookbot_bt.perception.locate.analyse` decide per face and end
whether the end is real (a seam, a groove, or the stripe going on past it on another
surface) and, where the stripe's end says little, move the edge toward the crossing of
the image's edge line with the laser line.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import DEPTH_STEP_M, Face
from bookbot_bt.perception.edges import MIN_EDGE_ROWS, Edges, face_lines
from bookbot_bt.perception.fuse import Ends

FloatArray = NDArray[np.float64]

#: A faint stripe ends abruptly when its last END_POINTS points keep ABRUPT_SHARE of its
#: median prominence.
END_POINTS = 3
ABRUPT_SHARE = 0.6

#: Stripe points past a face's end (off its depth line) that show the end is real.
MIN_BEYOND = 3

#: A sharp end (no rounding found) moves SHARP_SHARE of the way to the image's edge when
#: the two lie within SHARP_AGREE_M.
SHARP_SHARE = 0.5
SHARP_AGREE_M = 0.001


def abrupt_ends(snr: FloatArray) -> tuple[bool, bool]:
    """Whether a faint face's stripe ends abruptly at its left and right ends: its last
    END_POINTS points still reach ABRUPT_SHARE of the face's median prominence (the
    surface ended there), rather than fading out toward the noise (a rounded edge turning
    away, where the edge lies further out by an unknown amount)."""
    if len(snr) < 2 * END_POINTS:
        return False, False
    middle = float(np.median(snr))
    left = float(np.mean(snr[:END_POINTS]))
    right = float(np.mean(snr[-END_POINTS:]))
    return left >= ABRUPT_SHARE * middle, right >= ABRUPT_SHARE * middle


def sharp_edges(
    edges: Edges, left: NDArray[np.bool_], right: NDArray[np.bool_]
) -> tuple[FloatArray, FloatArray]:
    """The edges' y with the sharp ends marked in ``left`` / ``right`` (no rounding found)
    moved SHARP_SHARE of the way to where the image shows the edge (its line's crossing of
    the stripe), when that line is supported and lies within SHARP_AGREE_M of the stripe's
    estimate: two measurements of one edge. The stripe's end alone is placed half a point
    spacing past its last point, which the lens blur (it carries the stripe past the
    edge) makes an overshoot; the image's edge of a rounded edge whose bend the stripe
    does not show lies inside it (its shading): the mean of the two errs least on both."""
    y_left, y_right = edges.y_left.copy(), edges.y_right.copy()
    if edges.image_left is None or edges.image_right is None:
        return y_left, y_right
    for y, image, support, radius, marked in (
        (y_left, edges.image_left, edges.support_left, edges.radius_left, left),
        (y_right, edges.image_right, edges.support_right, edges.radius_right, right),
    ):
        use = marked & (radius == 0.0) & np.isfinite(image) & (support >= MIN_EDGE_ROWS)
        use &= np.abs(np.where(np.isfinite(image), image, y) - y) <= SHARP_AGREE_M
        y[use] = y[use] + SHARP_SHARE * (image[use] - y[use])
    return y_left, y_right


def faint_edges(
    edges: Edges,
    left: NDArray[np.bool_],
    right: NDArray[np.bool_],
    y_left: FloatArray | None = None,
    y_right: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """The edges' y with the ends marked in ``left`` / ``right`` moved to where the image
    shows the edge (the edge line's crossing of the laser line): a faint stripe fades out
    on a rounded edge well before the edge, so its end and rounding say little there."""
    y_left = edges.y_left.copy() if y_left is None else y_left.copy()
    y_right = edges.y_right.copy() if y_right is None else y_right.copy()
    if edges.image_left is not None and edges.image_right is not None:
        use_l = left & np.isfinite(edges.image_left) & (edges.support_left >= MIN_EDGE_ROWS)
        use_r = right & np.isfinite(edges.image_right) & (edges.support_right >= MIN_EDGE_ROWS)
        y_left[use_l] = edges.image_left[use_l]
        y_right[use_r] = edges.image_right[use_r]
    return y_left, y_right


def ends_seen(
    points: FloatArray, cols: FloatArray, faces: list[Face], ends: Ends
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Per face, whether its left and right ends are seen to be ends: a seam or a groove
    is there, or the stripe goes on past the end (toward the border) on another surface,
    at least MIN_BEYOND points off the face's depth line by a depth step."""
    seen_l = np.array([k != "gap" for k in ends.kind_left], bool)
    seen_r = np.array([k != "gap" for k in ends.kind_right], bool)
    if not faces:
        return seen_l, seen_r
    # every face's depth line at every point at once (Face.depth_at's operations)
    lines = face_lines(faces)
    x, y = points[:, 0], points[:, 1]
    off = np.abs(x - (lines[:, :1] + lines[:, 1:2] * (y - lines[:, 2:3]))) >= DEPTH_STEP_M
    last = np.array([(f.start, f.stop - 1) for f in faces], np.intp)
    beyond_l = np.count_nonzero(off & (cols < cols[last[:, :1]]), axis=1) >= MIN_BEYOND
    beyond_r = np.count_nonzero(off & (cols > cols[last[:, 1:]]), axis=1) >= MIN_BEYOND
    return seen_l | beyond_l, seen_r | beyond_r
