"""A stripe's end near the image border: the book's edge (seen in the laser-off frame)
or a cut, on small synthetic frames with known answers."""

from __future__ import annotations

import numpy as np

from bookbot_bt.perception.border import abrupt_end, edge_seen, edge_step


def _frame(edge_col: float, slope: float, beyond: float, cover: float = 100.0) -> np.ndarray:
    """A 440 x 512 laser-off frame: a cover right of a leaning edge through
    (edge_col, 240), ``beyond`` to its left, noise of 2 grey levels."""
    rows, cols = np.mgrid[0:440, 0:512].astype(np.float64)
    image = np.where(cols >= edge_col + slope * (rows - 240.0), cover, beyond)
    image += np.random.default_rng(5).normal(0.0, 2.0, image.shape)
    return np.clip(image, 0, 255).astype(np.uint8)


STEADY = np.full(30, 120.0)


def test_an_edge_near_the_border_is_seen_along_its_lean() -> None:
    for slope in (0.0, -0.25):
        frame = _frame(8.0, slope, beyond=30.0)
        assert abs(edge_step(frame, 8.0, 240.0, slope, 1) - 70.0) < 5.0
        assert edge_seen(frame, 8.0, 240.0, slope, 1, STEADY)
    # the same edge seen from the cover's other side: a book ending at the right border
    flipped = np.ascontiguousarray(_frame(8.0, 0.0, beyond=30.0)[:, ::-1])
    assert edge_seen(flipped, 503.0, 240.0, 0.0, -1, STEADY)


def test_a_leaning_edge_leaving_the_frame_is_seen_on_one_side() -> None:
    # an edge 5 px inside the border leaning 15 deg leaves the frame above the stripe:
    # the rows below show it alone
    frame = _frame(5.0, 0.27, beyond=30.0)
    assert abs(edge_step(frame, 5.0, 240.0, 0.27, 1) - 70.0) < 5.0
    assert edge_seen(frame, 5.0, 240.0, 0.27, 1, STEADY)
    # no step on the rows that remain: the cover runs on
    assert edge_step(_frame(5.0, 0.27, beyond=100.0), 5.0, 240.0, 0.27, 1) == 0.0


def test_a_cover_running_on_to_the_border_is_cut() -> None:
    frame = _frame(8.0, 0.0, beyond=100.0)  # no step: the book goes on past the stripe
    assert not edge_seen(frame, 8.0, 240.0, 0.0, 1, STEADY)
    # a print beside the stripe's end above it only (a title's letter) is no edge
    frame[150:232, 0:8] = 30
    assert edge_step(frame, 8.0, 240.0, 0.0, 1) == 0.0


def test_a_stripe_fading_out_is_no_edge_even_beside_a_step() -> None:
    fading = np.concatenate([np.linspace(20.0, 110.0, 10), np.full(20, 120.0)])
    assert not abrupt_end(fading, at_start=True)
    assert abrupt_end(fading, at_start=False)
    assert not edge_seen(_frame(8.0, 0.0, beyond=30.0), 8.0, 240.0, 0.0, 1, fading)
