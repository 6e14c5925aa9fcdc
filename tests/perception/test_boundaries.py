"""The paper's boundary rules on hand-built stripe points (sorted along y, descending)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import (
    fit_face,
    paper_boundaries,
    spine_faces,
    split_surfaces,
)


def _face(y_left: float, y_right: float, depth: float, step: float = 0.0005) -> NDArray[np.float64]:
    y = np.arange(y_left, y_right, -step)
    return np.column_stack([np.full(len(y), depth), y, np.zeros(len(y))])


def _points(*parts: NDArray[np.float64]) -> NDArray[np.float64]:
    pts = np.vstack(parts)
    out: NDArray[np.float64] = pts[np.argsort(-pts[:, 1], kind="stable")]
    return out


def test_points_closer_than_2mm_at_one_depth_are_one_surface() -> None:
    pts = _points(_face(0.05, 0.02, 0.25, step=0.0019))
    assert split_surfaces(pts) == [(0, len(pts))]
    assert paper_boundaries(pts) == []


def test_a_gap_of_2_to_5_mm_is_one_boundary_at_its_middle() -> None:
    for gap in (0.0021, 0.0035, 0.0049):
        left = _face(0.05, 0.02, 0.25)
        right = _face(left[-1, 1] - gap, -0.01, 0.25)
        (boundary,) = paper_boundaries(_points(left, right))
        assert boundary.kind == "boundary"
        assert abs(boundary.y_m - (left[-1, 1] - gap / 2)) < 1e-12


def test_a_gap_over_5_mm_is_empty_space_with_an_edge_on_each_side() -> None:
    pts = _points(_face(0.05, 0.02, 0.25), _face(0.012, -0.01, 0.25))
    left, right = paper_boundaries(pts)
    assert left.kind == right.kind == "edge"
    assert left.y_m > 0.0195 and right.y_m < 0.0125
    assert left.y_m - right.y_m > 0.005


def test_the_back_wall_seen_through_a_gap_is_not_a_spine() -> None:
    wall = _face(0.018, 0.004, 0.55)
    pts = _points(_face(0.05, 0.02, 0.25), wall, _face(0.002, -0.03, 0.252))
    faces = spine_faces(pts, split_surfaces(pts))
    assert len(faces) == 2
    assert all(abs(f.x0_m - 0.25) < 0.005 for f in faces)


def test_a_book_side_face_seen_through_a_gap_is_not_a_spine() -> None:
    y = np.linspace(0.0195, 0.0185, 20)
    side = np.column_stack([np.linspace(0.252, 0.30, 20), y, np.zeros(20)])
    pts = _points(_face(0.05, 0.02, 0.25), side, _face(0.01, -0.03, 0.25))
    faces = spine_faces(pts, split_surfaces(pts))
    assert len(faces) == 2


def test_a_depth_step_splits_touching_books_that_protrude_differently() -> None:
    pts = _points(_face(0.05, 0.02, 0.25), _face(0.0199, -0.01, 0.256))
    faces = spine_faces(pts, split_surfaces(pts))
    assert len(faces) == 2
    assert abs(faces[0].x0_m - 0.25) < 1e-6 and abs(faces[1].x0_m - 0.256) < 1e-6


def test_a_groove_between_touching_rounded_edges_splits_the_surface() -> None:
    y = np.arange(0.05, -0.01, -0.0005)
    radius = 0.003
    x = np.full(len(y), 0.25)
    near = np.abs(y - 0.02) < radius
    x[near] += radius - np.sqrt(radius**2 - (np.abs(y[near] - 0.02) - radius) ** 2)
    pts = np.column_stack([x, y, np.zeros(len(y))])
    faces = spine_faces(pts, split_surfaces(pts))
    assert len(faces) == 2
    assert pts[faces[0].stop - 1, 1] > 0.0195 > pts[faces[1].start, 1]


def test_the_face_line_ignores_the_rounded_ends() -> None:
    rng = np.random.default_rng(3)
    y = np.arange(0.03, -0.03, -0.0005)
    x = 0.25 + 0.1 * y + rng.normal(0, 3e-5, len(y))
    x[:4] += 0.002  # the stripe bends away on the rounded edges
    x[-4:] += 0.002
    face = fit_face(np.column_stack([x, y, np.zeros(len(y))]), 0, len(y))
    assert abs(face.slope - 0.1) < 0.01
    assert abs(face.depth_at(0.0) - 0.25) < 5e-5


def test_a_spine_face_running_on_into_its_side_face_is_split_at_the_corner() -> None:
    face = _face(0.05, 0.02, 0.25)
    y = np.linspace(0.0199, 0.0150, 12)
    side = np.column_stack([0.25 + (0.02 - y) * 6.0, y, np.zeros(len(y))])  # steep: a side
    pts = _points(face, side, _face(0.004, -0.03, 0.25))
    faces = spine_faces(pts, split_surfaces(pts))
    assert len(faces) == 2
    assert abs(pts[faces[0].stop - 1, 1] - 0.02) < 0.001


def test_a_stripe_broken_by_a_dark_title_stays_one_spine() -> None:
    left = _face(0.05, 0.021, 0.25)
    right = _face(0.017, -0.01, 0.25)  # 3.5 mm without stripe, no rounded edge on either side
    faces = spine_faces(_points(left, right), split_surfaces(_points(left, right)))
    assert len(faces) == 1
    # the same break with the ends bending away (rounded edges): two books
    bent_l, bent_r = left.copy(), right.copy()
    bent_l[-3:, 0] += [0.0004, 0.0009, 0.0016]
    bent_r[:3, 0] += [0.0016, 0.0009, 0.0004]
    pts = _points(bent_l, bent_r)
    assert len(spine_faces(pts, split_surfaces(pts))) == 2


def test_each_groove_is_cut_at_its_own_deepest_point() -> None:
    # three books of one depth, touching; V-grooves 2 mm deep at y = 30 mm and 10 mm,
    # their deepest points not on the grid's symmetric middle
    pts = _face(0.05, -0.01, 0.25)
    y = pts[:, 1]
    for centre in (0.0301, 0.0102):
        pts[:, 0] += np.maximum(0.002 - 0.8 * np.abs(y - centre), 0.0)
    faces = split_surfaces(pts)
    assert len(faces) == 3
    deepest = [int(np.argmin(np.abs(y - c))) for c in (0.0301, 0.0102)]
    assert faces[0][1] == deepest[0] and faces[1][0] == deepest[0] + 1
    assert faces[1][1] == deepest[1] and faces[2][0] == deepest[1] + 1


def test_a_thin_books_narrow_stripe_set_apart_is_a_spine_face() -> None:
    """A 6 mm book whose rounded edges leave 4 mm of stripe, between a gap and a groove:
    a face of its own with ``narrow_m`` (the paper's 5 mm drops it)."""
    left = _face(0.05, 0.02, 0.25)
    thin = _face(0.0075, 0.0037, 0.25)
    groove = np.array([[0.2512, 0.0033, 0.0], [0.2522, 0.0028, 0.0], [0.2512, 0.0023, 0.0]])
    right = _face(0.0018, -0.03, 0.25)
    pts = _points(left, thin, groove, right)
    assert len(spine_faces(pts, split_surfaces(pts))) == 2
    faces = spine_faces(pts, split_surfaces(pts), narrow_m=0.003)
    assert len(faces) == 3
    assert abs(pts[faces[1].start, 1] - 0.0075) < 1e-9
    assert 0.0035 < pts[faces[1].start, 1] - pts[faces[1].stop - 1, 1] < 0.005


def test_a_narrow_piece_running_on_into_a_face_is_no_spine() -> None:
    """3 mm of stripe cut off a wide spine by a few lost points (2.2 mm, one depth, no
    groove) is a piece of it, not a thin book, however narrow faces are admitted."""
    wide = _face(0.05, 0.019, 0.25)
    piece = _face(wide[-1, 1] - 0.0022, 0.013, 0.2503)
    other = _face(0.004, -0.03, 0.25)
    pts = _points(wide, piece, other)
    faces = spine_faces(pts, split_surfaces(pts), narrow_m=0.003)
    assert len(faces) == 2
    assert all(pts[f.start, 1] - pts[f.stop - 1, 1] > 0.02 for f in faces)


def test_stray_narrow_points_in_front_make_no_spine_row() -> None:
    """A few stray points 90 mm in front of the books (3.5 mm of them, apart from all)
    neither become a face nor set the front that the books are measured behind."""
    pts = _points(_face(0.05, 0.02, 0.25), _face(0.012, 0.0085, 0.16), _face(0.0, -0.03, 0.25))
    faces = spine_faces(pts, split_surfaces(pts), narrow_m=0.003)
    assert len(faces) == 2
    assert all(abs(f.x0_m - 0.25) < 1e-9 for f in faces)
