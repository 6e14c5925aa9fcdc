"""look_for_tipped: a book around the target whose lean changed makes the cause "tipped"."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.skills.close_look import CloseLook
from bookbot_bt.skills.locate_spine import LocateSpine
from bookbot_bt.skills.look_for_tipped import LookForTipped, tipped_books
from bookbot_bt.skills.scan_shelf import ScanShelf
from bookbot_bt.skills.support.books import ShelfBook
from tests.skills.rig import Rig, Status, blackboard, put, shelf_of

SPANS = [(110, 75), (70, 35), (15, -15), (-20, -52), (-57, -90)]


@pytest.fixture
def looked(rig: Rig) -> tuple[ShelfBook, ...]:
    """Scanned, the middle book located and looked at closely (/target/around)."""
    rig.books = shelf_of(SPANS)
    rig.base.pose = Pose2D(1.5, 0.65, math.pi / 2)  # in front of shelf A1's middle
    root = rig.tree(
        ScanShelf("scan", {"shelf": "A1"}),
        LocateSpine("locate", {"by": "index", "book": 2}),
        CloseLook("look", {}),
    )
    assert rig.run(root)[-1] == Status.SUCCESS
    around = blackboard("/target/around")
    assert len(around) == 5
    return tuple(around)


def look(rig: Rig, **params: object) -> list[Status]:
    put("/fetch/cause", "empty")
    return rig.run(rig.tree(LookForTipped("tipped", params)))


def test_a_neighbour_that_tipped_is_found(rig: Rig, looked: tuple[ShelfBook, ...]) -> None:
    rig.books[3].lean = math.radians(12.0)  # the right neighbour now leans on the target
    statuses = look(rig)
    assert statuses[-1] == Status.SUCCESS and Status.RUNNING in statuses
    assert blackboard("/fetch/tipped") == 1
    assert blackboard("/fetch/cause") == "tipped"
    assert rig.laser.history[-1] is False  # the look switched its laser off again


def test_books_standing_as_before_leave_the_cause(rig: Rig, looked: tuple[ShelfBook, ...]) -> None:
    rig.books[1].lean = math.radians(3.0)  # within the threshold: measurement, not tipping
    assert look(rig)[-1] == Status.SUCCESS
    assert blackboard("/fetch/tipped") == 0
    assert blackboard("/fetch/cause") == "empty"
    rig.books[1].lean = math.radians(3.0)
    assert look(rig, lean_rad=math.radians(2.0))[-1] == Status.SUCCESS
    assert blackboard("/fetch/tipped") == 1


def test_without_an_earlier_look_there_is_nothing_to_compare(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    assert look(rig)[-1] == Status.SUCCESS
    assert blackboard("/fetch/tipped") == 0
    assert rig.located == 0  # it did not move or look


def test_without_a_scanned_shelf_it_fails(rig: Rig, looked: tuple[ShelfBook, ...]) -> None:
    put("/shelf/id", None)
    assert look(rig)[-1] == Status.FAILURE


def _book(template: ShelfBook, left_mm: float, right_mm: float, lean_deg: float) -> ShelfBook:
    return replace(
        template,
        y_left_m=left_mm / 1e3,
        y_right_m=right_mm / 1e3,
        lean=math.radians(lean_deg),
        thickness_m=(left_mm - right_mm) / 1e3,
    )


def test_the_two_looks_are_registered_before_books_are_paired(
    looked: tuple[ShelfBook, ...],
) -> None:
    template = looked[0]
    before = [_book(template, 60, 40, 0), _book(template, 35, 15, 0), _book(template, 10, -10, 0)]
    # the hand moved 8 mm between the looks: every book seems shifted by 8 mm; the middle one
    # also leans now
    now = [_book(template, 68, 48, 0), _book(template, 43, 23, 9), _book(template, 18, -2, 1)]
    pairs = tipped_books(before, now, math.radians(5.0))
    assert [(was.y_left_m, found.y_left_m) for was, found in pairs] == [(0.035, 0.043)]
    # a book not seen again is not judged; nothing seen, nothing judged
    assert tipped_books(before, now[:1], math.radians(5.0)) == []
    assert tipped_books(before, [], math.radians(5.0)) == []
