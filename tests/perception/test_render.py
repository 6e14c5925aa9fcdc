"""The renderer: shapes, determinism, geometry of the stripe, shadows and ground truth."""

from __future__ import annotations

import math

import numpy as np

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.render import (
    BookBox,
    RenderOptions,
    ShelfScene,
    book_pose,
    ground_truth,
    random_shelf,
    render_pair,
    scan_pose,
    translation,
)


def _one_book_scene(lean: float = 0.0, thickness_m: float = 0.03) -> ShelfScene:
    book = BookBox(book_pose(0.0, 0.0, lean, thickness_m), thickness_m, 0.25, 0.18, title_seed=3)
    return ShelfScene((book,))


def test_frames_are_uint8_of_the_sensor_size_and_seeded(sensor: SensorModel) -> None:
    scene = random_shelf(np.random.default_rng(4))
    T = scan_pose(0.0)
    laser, plain = render_pair(scene, T, sensor, np.random.default_rng(1))
    again, _ = render_pair(scene, T, sensor, np.random.default_rng(1))
    assert laser.dtype == np.uint8 and laser.shape == (sensor.height, sensor.width)
    assert plain.shape == laser.shape
    assert np.array_equal(laser, again)
    assert laser.max() == 255  # the stripe saturates on bright covers
    assert int(plain.max()) < 230  # no stripe with the laser off


def test_stripe_lies_where_the_laser_plane_meets_the_spine(sensor: SensorModel) -> None:
    scene = _one_book_scene()
    T = scan_pose(0.0)
    options = RenderOptions(noise_sigma=0.0)
    laser, plain = render_pair(scene, T, sensor, np.random.default_rng(0), options)
    (truth,) = ground_truth(scene, T, sensor)
    col = round(0.5 * (truth.col_left + truth.col_right))
    diff = laser[:, col].astype(int) - plain[:, col].astype(int)
    assert abs(int(np.argmax(diff)) - truth.row) <= 1.0
    assert math.isclose(truth.thickness, 0.03)
    assert math.isclose(truth.y_left - truth.y_right, 0.03, rel_tol=1e-6)
    assert abs(truth.spine_x - 0.25) < 1e-9


def test_lean_and_width_of_a_leaning_book(sensor: SensorModel) -> None:
    lean = math.radians(15.0)
    scene = _one_book_scene(lean)
    (truth,) = ground_truth(scene, scan_pose(0.0), sensor)
    assert math.isclose(truth.lean, lean, abs_tol=1e-9)
    assert math.isclose((truth.y_left - truth.y_right) * math.cos(lean), 0.03, rel_tol=1e-6)


def test_a_low_block_in_front_casts_a_laser_shadow_the_camera_sees_over(
    sensor: SensorModel,
) -> None:
    far = BookBox(translation(0.0, 0.0, 0.0), 0.06, 0.25, 0.18)
    block = BookBox(translation(-0.11, 0.0, 0.0), 0.02, 0.069, 0.02)  # below the line of sight
    T = scan_pose(0.0)
    opts = RenderOptions(noise_sigma=0.0)
    rng = np.random.default_rng(0)
    shaded, shaded_plain = render_pair(ShelfScene((far, block)), T, sensor, rng, opts)
    alone, alone_plain = render_pair(ShelfScene((far,)), T, sensor, rng, opts)
    truth = ground_truth(ShelfScene((far,)), T, sensor)[0]
    cols = slice(int(truth.col_left) + 3, int(truth.col_right) - 2)
    rows = slice(round(truth.row) - 6, round(truth.row) + 7)  # the spine's stripe only
    lit_alone = ((alone.astype(int) - alone_plain.astype(int)) > 60)[rows].any(axis=0)[cols]
    lit_shaded = ((shaded.astype(int) - shaded_plain.astype(int)) > 60)[rows].any(axis=0)[cols]
    assert lit_alone.all()
    assert 0 < lit_shaded.sum() < 0.8 * lit_alone.sum()  # the block's shadow cuts the stripe


def test_ground_truth_lists_books_left_to_right_with_their_thickness(
    sensor: SensorModel,
) -> None:
    scene = random_shelf(np.random.default_rng(11))
    truths = ground_truth(scene, scan_pose(0.0, rng=np.random.default_rng(2)), sensor)
    assert len(truths) >= 3
    ys = [t.y_left for t in truths]
    assert ys == sorted(ys, reverse=True)
    for t in truths:
        assert math.isclose(t.thickness, scene.books[t.index].thickness_m)
        assert t.col_left < t.col_right


def test_random_shelves_hold_books_of_the_issue_without_overlaps() -> None:
    for seed in range(5):
        scene = random_shelf(np.random.default_rng(seed))
        assert len(scene.books) >= 10
        for book in scene.books:
            assert 0.012 <= book.thickness_m <= 0.050
            assert 0.2 <= book.height_m <= 0.31
            assert abs(book.lean) <= math.radians(25.0) + 1e-9
            corners = book.corners()
            assert corners[:, 2].min() > -1e-9  # standing on the board
            assert abs(corners[:, 1]).max() <= scene.shelf_length_m / 2
        # neighbours do not overlap at the board, listed left (+y) to right
        for left, right in zip(scene.books[:-1], scene.books[1:], strict=True):
            low_left = left.corners()[left.corners()[:, 2] < 1e-6, 1].min()
            low_right = right.corners()[right.corners()[:, 2] < 1e-6, 1].max()
            assert low_right <= low_left + 1e-9


def test_a_ghost_reflection_adds_a_weaker_second_stripe(sensor: SensorModel) -> None:
    scene = _one_book_scene()
    T = scan_pose(0.0)
    (truth,) = ground_truth(scene, T, sensor)
    col = round(0.5 * (truth.col_left + truth.col_right))
    clean = RenderOptions(noise_sigma=0.0)
    ghosted = RenderOptions(
        noise_sigma=0.0, ghost_gain=0.4, ghost_shift_px=20, ghost_cols=(col - 5, col + 5)
    )
    a, _ = render_pair(scene, T, sensor, np.random.default_rng(0), clean)
    b, _ = render_pair(scene, T, sensor, np.random.default_rng(0), ghosted)
    row = round(truth.row)
    assert int(b[row + 20, col]) - int(a[row + 20, col]) > 30
    assert int(b[row + 20, col]) < int(b[row, col])
    assert int(b[row + 20, col + 15]) == int(a[row + 20, col + 15])  # only in its columns


def test_a_moved_book_keeps_its_title(sensor: SensorModel) -> None:
    book = BookBox(translation(0.0, 0.0, 0.0), 0.03, 0.25, 0.18, title_seed=5)
    moved = book.moved(translation(0.001, 0.02, 0.0))
    assert np.array_equal(book.texture, moved.texture)
    assert moved.T_shelf_book[1, 3] == 0.02
