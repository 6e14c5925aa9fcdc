"""The finger rules on hand-built books and plates: wedge, tip, push back, stall, closing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.contact import PlateSamples, choose_push, inside, plate_samples, tilted
from bookbot_bt.drivers.sim.geometry import FloatArray, book_pose, lean_of, transform
from bookbot_bt.drivers.sim.grip import close_on

THICK_M = 0.030
PLATE = {"length_m": 0.09, "width_m": 0.03, "thickness_m": 0.0015}
#: Plate axes in the shelf frame: fingers pointing down (x_p = -z_S), the plate's width
#: along the shelf's x (y_p = -x_S), its sliding axis along y (z_p = +y_S).
R_PLATE = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])


def _book(y_m: float = 0.0, spine_x_m: float = 0.0) -> SimBook:
    T = book_pose(spine_x_m, y_m + THICK_M / 2, 0.0, THICK_M)
    return SimBook(
        id="T-0-00",
        shelf="T",
        board=0,
        index=0,
        thickness_m=THICK_M,
        height_m=0.25,
        depth_m=0.2,
        mass_kg=0.3,
        edge_radius_m=0.003,
        albedo=0.4,
        title_seed=1,
        T_shelf_book=T,
        T_world_book=T,
    )


def _plate_at(y_m: float, tip_z_m: float) -> FloatArray:
    """A plate centred at shelf y ``y_m``, x 0.02, its tip at ``tip_z_m``."""
    return transform(R_PLATE, (0.02, y_m, tip_z_m + PLATE["length_m"] / 2))


def _samples(
    y_m: float, tip_z_m: float, inward: float = -1.0, inner: float | None = None
) -> PlateSamples:
    return plate_samples(
        "finger",
        _plate_at(y_m, tip_z_m),
        PLATE["length_m"],
        PLATE["width_m"],
        PLATE["thickness_m"],
        inward,
        inner,
    )


@pytest.mark.parametrize(
    ("overlap_mm", "kind"),
    [(0.5, "aside"), (1.9, "aside"), (3.0, "tilt"), (5.5, "tilt"), (8.0, "back"), (14.0, "back")],
)
def test_how_deep_the_plate_sits_in_the_book_chooses_the_rule(overlap_mm: float, kind: str) -> None:
    book = _book()
    # a plate whose far face is overlap_mm inside the book's left (+y) face
    y = THICK_M / 2 - overlap_mm / 1000 + PLATE["thickness_m"] / 2
    local = inside(book, _samples(y, 0.2).points)
    assert len(local)
    push = choose_push(book, local, wedge_m=0.002, tilt_m=0.006, shelf_depth_m=0.3)
    assert push.kind == kind
    if kind == "aside":  # the finger is on the book's left, so the book moves right
        assert push.amount == pytest.approx(-(overlap_mm / 1000 + 0.0003), abs=1e-6)
    if kind == "tilt":
        assert push.amount < 0  # the top tips away from the finger, toward -y


def test_a_book_against_the_back_wall_stalls_the_finger() -> None:
    book = _book()  # 0.2 m deep, on a board only 0.21 m deep: no room to slide back
    local = inside(book, _samples(0.0, 0.2).points)
    push = choose_push(book, local, wedge_m=0.002, tilt_m=0.006, shelf_depth_m=0.21)
    assert push.kind == "stall" and book.id in push.reason


def test_tipping_keeps_the_book_on_its_far_bottom_edge() -> None:
    book = _book()
    T = tilted(book, math.radians(-5.0))
    assert math.degrees(lean_of(T)) == pytest.approx(-5.0)
    # the -y bottom edge stays where it was, on the board
    corner_before = book.T_shelf_book @ np.array([0.0, -THICK_M / 2, 0.0, 1.0])
    corner_after = T @ np.array([0.0, -THICK_M / 2, 0.0, 1.0])
    assert corner_after[:3] == pytest.approx(corner_before[:3], abs=1e-12)


def test_closing_on_a_book_between_the_plates_measures_its_thickness() -> None:
    book = _book()
    opening = THICK_M + 0.004
    centre = 0.001  # the gripper 1 mm left of the book's middle
    left = _samples(centre + opening / 2 + 0.00075, 0.2, inward=-1.0, inner=0.002)
    right = _samples(centre - opening / 2 - 0.00075, 0.2, inward=1.0, inner=0.002)
    result = close_on([book], left, right, opening)
    assert result.books == (book,)
    assert result.width_m == pytest.approx(THICK_M, abs=1e-9)
    assert result.travel_left_m == pytest.approx(0.003, abs=1e-9)
    assert result.travel_right_m == pytest.approx(0.001, abs=1e-9)
    # the plates reach 0.05 m down the book's side over their 0.03 m width
    assert result.patch_left_m2 == pytest.approx(0.05 * 0.03, rel=0.15)
    assert result.clean(150e-6)


def test_closing_on_nothing_finds_nothing() -> None:
    book = _book(y_m=0.2)
    left = _samples(0.02, 0.2, inward=-1.0, inner=0.002)
    right = _samples(-0.02, 0.2, inward=1.0, inner=0.002)
    result = close_on([book], left, right, 0.04)
    assert result.books == () and result.width_m == 0.0


def test_a_leaning_book_is_tipped_about_the_corner_it_rests_on() -> None:
    # the book leans left (toward +y) by 10 deg, resting on its +y bottom corner
    book = _book()
    book.T_shelf_book = book_pose(0.0, THICK_M / 2, math.radians(10.0), THICK_M)
    corner = np.array([0.0, THICK_M / 2, 0.0, 1.0])
    for angle in (math.radians(-4.0), math.radians(3.0)):
        T = tilted(book, angle)
        assert lean_of(T) == pytest.approx(math.radians(10.0) + angle)
        assert (T @ corner)[:3] == pytest.approx((book.T_shelf_book @ corner)[:3], abs=1e-12)
    # past upright it turns about the other corner
    T = tilted(book, math.radians(-15.0))
    assert lean_of(T) == pytest.approx(math.radians(-5.0))
    assert (T @ corner)[2] > 0.0
