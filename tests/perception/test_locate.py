"""`locate_books` end to end on rendered shelves, and on every kind of bad input."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest

from bookbot_bt.perception import BookPose, PerceptionError, SensorModel, locate_books
from bookbot_bt.perception.evaluate import Score, bench_scene
from bookbot_bt.perception.render import (
    BookBox,
    ShelfScene,
    ground_truth,
    render_pair,
    scan_pose,
    translation,
)


@pytest.fixture(scope="module")
def rendered(sensor: SensorModel) -> list[tuple[Any, Any, Any]]:
    frames = []
    for i in range(6):
        scene, T, options, rng = bench_scene(11, i)
        laser, plain = render_pair(scene, T, sensor, rng, options)
        frames.append((laser, plain, ground_truth(scene, T, sensor)))
    return frames


def test_books_are_found_to_the_targets_on_rendered_shelves(
    sensor: SensorModel, rendered: list[tuple[Any, Any, Any]]
) -> None:
    score = Score()
    for laser, plain, truths in rendered:
        score.add(locate_books(laser, sensor, plain), truths)
    summary = score.summary()
    assert summary["books"] >= 20
    assert summary["recall"] >= 0.95 and summary["precision"] >= 0.95
    assert summary["boundary_median_mm"] <= 0.5
    assert summary["lean_median_deg"] <= 0.5
    assert summary["thickness_median_mm"] <= 1.0


def test_the_default_method_beats_the_papers(
    sensor: SensorModel, rendered: list[tuple[Any, Any, Any]]
) -> None:
    fit, paper = Score(), Score()
    for laser, plain, truths in rendered:
        fit.add(locate_books(laser, sensor, plain), truths)
        paper.add(locate_books(laser, sensor, plain, method="paper"), truths)
    assert fit.summary()["boundary_median_mm"] < paper.summary()["boundary_median_mm"]
    assert fit.summary()["lean_p95_deg"] < paper.summary()["lean_p95_deg"]


def test_books_come_left_to_right_and_are_frozen(
    sensor: SensorModel, rendered: list[tuple[Any, Any, Any]]
) -> None:
    laser, plain, _ = rendered[0]
    books = locate_books(laser, sensor, plain)
    assert [b.y_left for b in books] == sorted((b.y_left for b in books), reverse=True)
    for book in books:
        assert book.y_left > book.y_right
        assert math.isclose(book.thickness, (book.y_left - book.y_right) * math.cos(book.lean))
        assert book.col_left < book.col_right
    with pytest.raises(dataclasses.FrozenInstanceError):
        books[0].lean = 0.0  # type: ignore[misc]


def test_the_laser_frame_alone_also_works(
    sensor: SensorModel, rendered: list[tuple[Any, Any, Any]]
) -> None:
    score = Score()
    for laser, _, truths in rendered[:3]:
        score.add(locate_books(laser, sensor), truths)
    assert score.recall >= 0.8
    assert score.summary()["lean_median_deg"] <= 1.0


def test_a_book_cut_by_the_image_border_is_partial(sensor: SensorModel) -> None:
    books = tuple(
        BookBox(translation(0.0, y, 0.0), 0.04, 0.25, 0.18, title_seed=i)
        for i, y in enumerate((0.12, 0.07, 0.02, -0.03))
    )
    T = scan_pose(0.0)
    laser, plain = render_pair(ShelfScene(books), T, sensor, np.random.default_rng(0))
    truths = ground_truth(ShelfScene(books), T, sensor)
    assert truths[0].partial and not truths[1].partial
    found = locate_books(laser, sensor, plain)
    assert found[0].partial
    assert not any(b.partial for b in found[1:])
    assert len(found) == 4


def test_a_book_ending_a_few_pixels_inside_the_border_is_whole(sensor: SensorModel) -> None:
    """The partial mark comes from the evidence, not a margin: a book whose edge lies about
    5 px inside the frame, with the frame's border beyond it, is whole; the same row slid
    so that the first book runs into the border, partial."""
    T = scan_pose(0.0)

    def shelf(y0: float) -> ShelfScene:
        return ShelfScene(
            tuple(
                BookBox(translation(0.0, y, 0.0), 0.03, 0.25, 0.18, title_seed=i)
                for i, y in enumerate((y0, y0 - 0.045, y0 - 0.09))
            )
        )

    for y0, cut in ((0.1185, False), (0.125, True)):
        scene = shelf(y0)
        truths = ground_truth(scene, T, sensor)
        assert truths[0].partial == cut
        if not cut:
            assert 4.5 < truths[0].col_left < 7.0
        laser, plain = render_pair(scene, T, sensor, np.random.default_rng(0))
        found = locate_books(laser, sensor, plain)
        assert len(found) == 3
        assert found[0].partial == cut
        assert (found[0].kind_left == "border") == cut
        assert not any(b.partial for b in found[1:])


def test_a_seam_a_few_pixels_inside_the_border_ends_a_book(sensor: SensorModel) -> None:
    """A book flush against a neighbour that runs on past the frame's border, their seam
    about 9 px inside the frame: the seam lies in the columns that barrel distortion pulls
    outside the rectified frame's width, and is still found: the book is whole."""
    T = scan_pose(0.0)
    y0 = 0.1165

    def square(albedo: float, seed: int) -> dict[str, Any]:
        return {"edge_radius_m": 0.0005, "albedo": albedo, "title_seed": seed}

    scene = ShelfScene(
        (
            BookBox(translation(0.0, y0 + 0.035, 0.0), 0.04, 0.25, 0.18, **square(0.25, 1)),
            BookBox(translation(0.0, y0, 0.0), 0.03, 0.25, 0.18, **square(0.45, 2)),
            BookBox(translation(0.0, y0 - 0.045, 0.0), 0.03, 0.25, 0.18, title_seed=3),
        )
    )
    truth = ground_truth(scene, T, sensor)[0]
    assert not truth.partial and 7.0 < truth.col_left < 10.0
    for seed in range(3):
        laser, plain = render_pair(scene, T, sensor, np.random.default_rng(seed))
        found = [b for b in locate_books(laser, sensor, plain) if not b.partial]
        (book,) = [b for b in found if abs(b.y_right - truth.y_right) < 0.003]
        assert book.kind_left == "seam"
        assert abs(book.y_left - truth.y_left) < 0.001


def test_a_frame_with_no_stripe_gives_no_books(sensor: SensorModel) -> None:
    blank = np.full((sensor.height, sensor.width), 90, np.uint8)
    assert locate_books(blank, sensor) == []
    assert locate_books(blank, sensor, blank) == []
    assert locate_books(np.zeros_like(blank), sensor) == []


@pytest.mark.parametrize(
    ("image", "match"),
    [
        (np.zeros((440, 512), np.float32), "uint8"),
        (np.zeros((440, 512, 3), np.uint8), "one grey channel"),
        (np.zeros((480, 640), np.uint8), "640 x 480"),
        (np.zeros((0, 512), np.uint8), "empty"),
        ([[0, 1], [2, 3]], "numpy array"),
    ],
)
def test_bad_frames_raise_a_clear_perception_error(
    sensor: SensorModel, image: Any, match: str
) -> None:
    with pytest.raises(PerceptionError, match=match) as info:
        locate_books(image, sensor)
    assert info.value.source == "laser_image"
    good = np.zeros((sensor.height, sensor.width), np.uint8)
    with pytest.raises(PerceptionError, match="scene_image"):
        locate_books(good, sensor, image)


def test_an_unknown_method_is_refused(sensor: SensorModel) -> None:
    with pytest.raises(ValueError, match="method"):
        locate_books(np.zeros((440, 512), np.uint8), sensor, method="hough")


def test_book_pose_json_has_units_in_the_names() -> None:
    pose = BookPose(0.02, -0.01, 0.25, math.radians(10), 0.0295)
    data = pose.to_json()
    assert data["lean_deg"] == pytest.approx(10.0)
    assert {"y_left_m", "y_right_m", "spine_x_m", "thickness_m", "partial"} <= set(data)


def test_undistorting_the_frames_first_gives_the_same_books(
    sensor: SensorModel, rendered: list[tuple[Any, Any, Any]]
) -> None:
    laser, plain, _ = rendered[1]
    default = locate_books(laser, sensor, plain)
    frames_first = locate_books(laser, sensor, plain, undistort_frames=True)
    assert len(default) == len(frames_first)
    for a, b in zip(default, frames_first, strict=True):
        if a.partial or b.partial:  # the undistorted frame loses the border's corners
            continue
        assert abs(a.y_left - b.y_left) < 0.001 and abs(a.y_right - b.y_right) < 0.001
        assert abs(a.lean - b.lean) < math.radians(0.5)
    with pytest.raises(ValueError, match="estimator"):
        locate_books(laser, sensor, plain, estimator="median")
