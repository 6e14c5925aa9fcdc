"""Stripe columns that measure nothing: a ghost's few columns in front of the stripe are
dropped, and faces broken only by lost columns (a burnt-out cover, a ghost) are one."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import fit_face
from bookbot_bt.perception.edges import Edges, join_unsupported
from bookbot_bt.perception.spikes import across_lost, in_front_spikes


def _row(cols: NDArray[np.float64], depth_m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points (x depth, y, z) of stripe columns at 0.5 mm per column, left to right."""
    y = 0.06 - 0.0005 * (cols - cols[0])
    return np.column_stack([depth_m, y, np.zeros_like(y)])


def test_a_few_columns_in_front_of_both_neighbours_are_dropped() -> None:
    cols = np.arange(100.0, 160.0)
    depth = np.full(len(cols), 0.25)
    depth[20:23] = 0.21  # a ghost's three columns, 40 mm in front of the spine
    depth[40:43] = 0.29  # three columns behind: the back wall through a narrow gap
    spikes = in_front_spikes(cols, _row(cols, depth))
    assert spikes[20:23].all()
    assert spikes.sum() == 3  # the gap's columns are kept


def test_a_run_as_wide_as_a_book_or_beside_a_step_is_kept() -> None:
    cols = np.arange(100.0, 160.0)
    depth = np.full(len(cols), 0.25)
    depth[20:34] = 0.24  # 7 mm wide and 10 mm in front: a protruding book
    assert not in_front_spikes(cols, _row(cols, depth)).any()
    depth = np.full(len(cols), 0.25)
    depth[20:23] = 0.21
    depth[23:] = 0.27  # the two sides disagree: a depth step, not one surface
    assert not in_front_spikes(cols, _row(cols, depth)).any()


def test_faces_broken_only_by_lost_columns_are_one_surface() -> None:
    cols = np.concatenate([np.arange(100.0, 130.0), np.arange(139.0, 170.0)])
    rng = np.random.default_rng(3)
    points = _row(cols, 0.25 + rng.normal(0.0, 3e-5, len(cols)))
    left, right = fit_face(points, 0, 30), fit_face(points, 30, len(cols))
    burnt = set(range(130, 139))
    assert across_lost(points, cols, left, right, burnt)
    # a column between them that the stripe simply missed (a dark gap): two books
    assert not across_lost(points, cols, left, right, burnt - {134})
    # the same break in front of a face 2 mm deeper: two books
    points[30:, 0] += 0.002
    left, right = fit_face(points, 0, 30), fit_face(points, 30, len(cols))
    assert not across_lost(points, cols, left, right, burnt)


def test_a_break_of_lost_columns_is_joined_only_without_an_image_edge() -> None:
    cols = np.concatenate([np.arange(100.0, 130.0), np.arange(139.0, 170.0)])
    rng = np.random.default_rng(5)

    def edges(support: int) -> Edges:
        z = np.zeros(2)
        lines = (((0.0, 0.0, 0.0),) * 2,) * 2
        s = np.full(2, support)
        return Edges(z, z, z, np.zeros((2, 2)), np.zeros((2, 2)), lines, s, s, z, z, z)

    # the left piece runs on into a neighbour's turned edge (its line tilts), flat only
    # next to the break: the pieces' own lines do not meet, their points there do
    depth = 0.25 + rng.normal(0.0, 3e-5, len(cols))
    depth[:24] += 0.3 * 0.0005 * (24 - np.arange(24))
    points = _row(cols, depth)
    faces = [fit_face(points, 0, 30), fit_face(points, 30, len(cols))]
    lost = np.arange(130.0, 139.0)
    assert len(join_unsupported(points, faces, edges(10))) == 2  # the lines' rule alone

    (one,) = join_unsupported(points, faces, edges(10), cols, lost)
    assert (one.start, one.stop) == (0, len(cols))
    # a straight image edge at the break: the seam of two flush books, kept apart
    assert len(join_unsupported(points, faces, edges(70), cols, lost)) == 2
