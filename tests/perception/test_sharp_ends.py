"""A sharp spine edge (a box, no rounding): the stripe's end and the laser-off frame's edge
measure it together, so sharp books are not too thick by what the lens blur carries the
stripe past the edge."""

from __future__ import annotations

import numpy as np

from bookbot_bt.perception import SensorModel, locate_books
from bookbot_bt.perception.render import (
    BookBox,
    RenderOptions,
    ShelfScene,
    ground_truth,
    render_pair,
    scan_pose,
    translation,
)


def test_sharp_boxes_come_out_within_half_a_millimetre_of_their_thickness(
    sensor: SensorModel,
) -> None:
    errors = []
    for seed in range(3):
        rng = np.random.default_rng([31, seed])
        books = tuple(
            BookBox(translation(0.0, y, 0.0), t, 0.25, 0.18, 0.0, albedo=0.45, title_seed=k)
            for k, (y, t) in enumerate(((0.0, 0.025), (-0.055, 0.035)))
        )
        scene, T = ShelfScene(books), scan_pose(float(rng.uniform(-0.01, 0.01)))
        laser, plain = render_pair(scene, T, sensor, rng, RenderOptions(noise_sigma=1.5))
        truths = ground_truth(scene, T, sensor)
        found = locate_books(laser, sensor, plain)
        assert len(found) == len(truths) == 2
        for book, truth in zip(found, truths, strict=True):
            errors.append(book.thickness - truth.thickness)
    # the stripe's end alone (half a point spacing past its last point) made these about
    # 1 mm too thick
    assert abs(float(np.median(errors))) < 0.0007
    assert max(abs(e) for e in errors) < 0.0025
