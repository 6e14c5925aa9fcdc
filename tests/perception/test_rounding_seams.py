"""The new boundary steps on small synthetic inputs with known answers: each edge's
rounding from the stripe's arc, seams in the laser-off frame, grooves' bottoms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bookbot_bt.perception.boundaries import fit_face
from bookbot_bt.perception.edges import Edges
from bookbot_bt.perception.fuse import resolve
from bookbot_bt.perception.locate import row_slope
from bookbot_bt.perception.rounding import fit_rounding
from bookbot_bt.perception.seams import find_seams


def _face_points(
    radius_m: float, lean: float, rng: np.random.Generator, fade_deg: float = 60.0
) -> tuple[np.ndarray, float, float]:
    """Stripe points across a 30 mm spine whose edges are rounded with ``radius_m``, the
    stripe fading at ``fade_deg`` on each arc; its true edges' y (left, right)."""
    stretch = 1.0 / math.cos(lean)
    left, width = 0.03, 0.03 * stretch
    lost = radius_m * (1.0 - math.sin(math.radians(fade_deg))) * stretch
    y = np.arange(left - lost, left - width + lost, -5e-4)
    d_left = (left - y) / stretch
    d_right = (y - (left - width)) / stretch
    depth = np.zeros_like(y)
    for d in (d_left, d_right):
        k = np.clip(radius_m - d, 0.0, radius_m)
        depth += radius_m - np.sqrt(np.maximum(radius_m**2 - k**2, 0.0))
    x = 0.25 + depth + rng.normal(0.0, 3e-5, len(y))
    return np.column_stack([x, y, np.zeros_like(y)]), left, left - width


@pytest.mark.parametrize("radius_m", [0.0, 0.002, 0.004, 0.006])
@pytest.mark.parametrize("lean", [0.0, 0.4])
def test_the_rounding_of_both_edges_is_measured_from_the_arc(radius_m: float, lean: float) -> None:
    rng = np.random.default_rng(4)
    points, y_left, y_right = _face_points(radius_m, lean, rng)
    face = fit_face(points, 0, len(points))
    left, right = fit_rounding(points, [face], np.array([lean]))
    assert abs(points[0, 1] + left.offset_m[0] - y_left) < 6e-4
    assert abs(points[-1, 1] - right.offset_m[0] - y_right) < 6e-4
    assert abs(left.radius_m[0] - radius_m) < 2.6e-3
    if radius_m == 0.0:
        assert not left.bent[0] and left.radius_m[0] == 0.0


def _seam_image(col: float, slope: float, depth_grey: float) -> np.ndarray:
    """A 440 x 512 float frame: two covers meeting along a dark line through (col, 240)
    with d col / d row = slope, ``depth_grey`` darker than the covers, 1.5 px wide."""
    rows, cols = np.mgrid[0:440, 0:512].astype(np.float64)
    line = col + slope * (rows - 240.0)
    image = np.where(cols < line, 110.0, 100.0)
    image -= depth_grey * np.exp(-0.5 * ((cols - line) / 0.9) ** 2)
    image += np.random.default_rng(0).normal(0, 1.0, image.shape)
    return image.astype(np.float32)


def _stripe(c0: float, c1: float) -> tuple[np.ndarray, np.ndarray]:
    """Stripe pixels along row 240 and points on a flat face 0.25 m away (fx 490)."""
    cols = np.arange(c0, c1, 1.0)
    y = -(cols - 256.0) / 490.0 * 0.25
    points = np.column_stack([np.full_like(y, 0.25), y, np.zeros_like(y)])
    points[:, 0] += np.random.default_rng(1).normal(0, 2e-5, len(y))
    return np.column_stack([cols, np.full_like(cols, 240.0)]), points


@pytest.mark.parametrize("slope", [0.0, math.tan(math.radians(20.0))])
def test_a_seam_of_known_contrast_and_angle_splits_a_face(slope: float) -> None:
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))
    image = _seam_image(241.3, slope, 12.0)
    (seam,) = find_seams(image, 0, points, pixels, [face], np.array([slope]), 490.0)
    assert abs(seam.col - 241.3) < 0.5
    assert abs(seam.y_m - (-(241.3 - 256.0) / 490.0 * 0.25)) < 3e-4
    assert 0.5 < seam.confidence <= 1.0
    # at the wrong angle the line does not run along the samples: no seam
    assert find_seams(image, 0, points, pixels, [face], np.array([slope + 0.4]), 490.0) == []


def test_a_seam_off_the_merged_faces_slope_is_found_at_the_rows_slope() -> None:
    # two flush books standing upright (the seam vertical); the merged face's slope, from
    # its outer edges, is 0.06 off (2 px per stretch of rows): at that slope the seam's
    # line smears across the stretches; at the row's slope it runs along the samples
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))
    image = _seam_image(241.3, 0.0, 12.0)
    wrong = np.array([0.06])
    assert find_seams(image, 0, points, pixels, [face], wrong, 490.0) == []
    (seam,) = find_seams(image, 0, points, pixels, [face], wrong, 490.0, row_slope=0.0)
    assert abs(seam.col - 241.3) < 0.5
    # a row's slope within ROW_SLOPE_DIFF of the face's own adds nothing
    near = find_seams(image, 0, points, pixels, [face], wrong, 490.0, row_slope=0.05)
    assert near == []


def test_the_rows_slope_is_the_median_of_the_supported_edge_lines_or_upright() -> None:
    def edges(slopes: list[tuple[float, float]], support: list[tuple[int, int]]) -> Edges:
        n = len(slopes)
        lines = tuple(((0.0, a, 0.0), (0.0, b, 0.0)) for a, b in slopes)
        z = np.zeros(n)
        return Edges(
            z, z, z, np.zeros((n, 2)), np.zeros((n, 2)), lines,
            np.array([a for a, _ in support]), np.array([b for _, b in support]),
            z, z, z,
        )  # fmt: skip

    # the leaning book's edges (0.3) and the unsupported line (0.9) are outvoted
    e = edges([(0.01, 0.02), (0.3, 0.3), (0.9, 0.0)], [(72, 60), (55, 70), (10, 72)])
    assert row_slope(e) == pytest.approx(0.02)
    # no supported line: the upright slope (the face's own, from unsupported lines, may
    # be anything)
    assert row_slope(edges([(0.4, 0.4)], [(10, 20)])) == 0.0


def test_a_thin_book_at_a_sharp_face_end_keeps_its_seam() -> None:
    # two covers 3 grey levels apart meet 6.3 mm from the face's right end (a 6 mm book
    # there), no crack: the weaker rules kept 7 mm from every end; with the ends'
    # roundings known (sharp: no arc), 6 mm is enough
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))
    col = 329.0 - 0.0063 * 490.0 / 0.25
    cols = np.mgrid[0:440, 0:512][1].astype(np.float64)
    noise = np.random.default_rng(0).normal(0, 1.0, cols.shape)
    image = (np.where(cols < col, 103.0, 100.0) + noise).astype(np.float32)
    slope = np.zeros(1)
    assert find_seams(image, 0, points, pixels, [face], slope, 490.0) == []
    sharp = (np.zeros(1), np.zeros(1))
    (seam,) = find_seams(image, 0, points, pixels, [face], slope, 490.0, radii=sharp)
    assert abs(seam.col - col) < 1.0
    # an end rounded with 5 mm keeps the seams 6.5 mm away: none
    rounded = (np.zeros(1), np.full(1, 0.005))
    assert find_seams(image, 0, points, pixels, [face], slope, 490.0, radii=rounded) == []


def test_a_print_over_part_of_the_height_is_no_seam() -> None:
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))
    image = np.full((440, 512), 105.0, np.float32)
    image[120:300, 240:242] = 60.0  # a rule over part of the spine (no title below it)
    image += np.random.default_rng(2).normal(0, 1.0, image.shape).astype(np.float32)
    assert find_seams(image, 0, points, pixels, [face], np.array([0.0]), 490.0) == []
    image[300:440, 240:242] = 60.0  # the same line down to the board: a seam
    assert len(find_seams(image, 0, points, pixels, [face], np.array([0.0]), 490.0)) == 1


def test_touching_rounded_edges_meet_at_the_grooves_bottom() -> None:
    y = np.arange(0.02, -0.02, -5e-4)
    bottom = -0.00037
    x = 0.25 + np.maximum(0.0, 0.003 - np.abs(y - bottom) * 1.0) ** 2 / 0.003 * 0.5
    points = np.column_stack([x, y, np.zeros_like(y)])
    k = int(np.argmax(x))
    faces = [fit_face(points, 0, k), fit_face(points, k + 1, len(y))]
    out, ends = resolve(points, faces, [])
    assert len(out) == 2
    assert ends.kind_right[0] == "groove" and ends.kind_left[1] == "groove"
    assert abs(ends.fixed_right[0] - bottom) < 2e-4
    assert ends.fixed_right[0] == ends.fixed_left[1]
    assert 0.5 < ends.confidence_right[0] <= 1.0


def test_a_seam_a_pixel_off_the_faces_slope_still_splits_it() -> None:
    # a thin crack whose line runs 2 px off the slope the face's edges gave over the
    # 210 rows sampled (the edges' slope error), with light title letters crossing it
    # beside the stripe (a print across the seam): one seam, where it crosses the stripe
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))
    rows, cols = np.mgrid[0:440, 0:512].astype(np.float64)
    line = 241.0 + 0.01 * (rows - 240.0)
    image = np.where(cols < line, 108.0, 100.0)
    image -= 14.0 * np.exp(-0.5 * ((cols - line) / 0.45) ** 2)
    image[225:255, 200:290] = 150.0  # light letters over the seam, next to the stripe
    image += np.random.default_rng(3).normal(0, 1.0, image.shape)
    (seam,) = find_seams(image.astype(np.float32), 0, points, pixels, [face], np.zeros(1), 490.0)
    assert abs(seam.col - 241.0) < 1.0


def _weak_seam_image(col: float, line_grey: float, step_grey: float) -> np.ndarray:
    """A 440 x 512 frame of two flush covers ``step_grey`` apart meeting along a faint
    crack ``line_grey`` deep at ``col`` (upright), under noise of 2 grey levels."""
    cols = np.mgrid[0:440, 0:512][1].astype(np.float64)
    image = np.where(cols < col, 100.0 + step_grey, 100.0)
    image -= line_grey * np.exp(-0.5 * ((cols - col) / 0.9) ** 2)
    image += np.random.default_rng(6).normal(0, 2.0, image.shape)
    return image.astype(np.float32)


def test_a_faint_crack_along_a_change_of_cover_splits_a_face_but_not_near_its_end() -> None:
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))

    def seams(col: float, step_grey: float) -> list[float]:
        image = _weak_seam_image(col, 1.0, step_grey)
        return [s.col for s in find_seams(image, 0, points, pixels, [face], np.zeros(1), 490.0)]

    # a crack a few noise sigmas deep in every stretch, where the cover changes: a seam
    (col,) = seams(241.0, 3.0)
    assert abs(col - 241.0) < 1.0
    # the same crack without a change of cover (a letter's stroke, a rule): no seam
    assert seams(241.0, 0.0) == []
    # the same 5 mm from the face's end: where a rounded edge's arc begins, the shading
    # turns along the whole spine as at a seam
    assert seams(160.0, 3.0) == []


def _crack_image(
    col: float, crack_grey: float, *, weak_rows: tuple[int, int] = (0, 0), weak_grey: float = 0.0
) -> np.ndarray:
    """Two flush covers of one grey (no change of cover) meeting along an upright crack
    ``crack_grey`` deep (``weak_grey`` in ``weak_rows``), under noise of 2 grey levels."""
    rows, cols = np.mgrid[0:440, 0:512].astype(np.float64)
    depth = np.where((rows >= weak_rows[0]) & (rows < weak_rows[1]), weak_grey, crack_grey)
    image = 100.0 - depth * np.exp(-0.5 * ((cols - col) / 0.9) ** 2)
    image = image + np.random.default_rng(7).normal(0, 2.0, image.shape)
    out: np.ndarray = image.astype(np.float32)
    return out


def test_a_crack_over_the_whole_height_splits_flush_covers_of_one_grey() -> None:
    pixels, points = _stripe(150.0, 330.0)
    face = fit_face(points, 0, len(points))

    def seams(image: np.ndarray) -> list[float]:
        return [s.col for s in find_seams(image, 0, points, pixels, [face], np.zeros(1), 490.0)]

    # a crack of about 5 noise sigmas, fainter (about 3.3) in one stretch of rows below
    # the stripe: no change of cover, and not every stretch reaches the strong line's
    # 3.5 sigmas; it runs over the whole height, so it is a seam
    image = _crack_image(241.0, 4.0, weak_rows=(330, 360), weak_grey=2.9)
    (col,) = seams(image)
    assert abs(col - 241.0) < 1.0
    # the same crack missing from one stretch (a print over part of the height): none
    assert seams(_crack_image(241.0, 4.0, weak_rows=(330, 360), weak_grey=0.0)) == []
    # fainter still in that stretch (under 3 sigmas): a print, not a seam
    assert seams(_crack_image(241.0, 4.0, weak_rows=(330, 360), weak_grey=1.5)) == []
