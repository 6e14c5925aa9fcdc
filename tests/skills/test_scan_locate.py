"""scan_shelf merges views into one list; locate_spine picks the target three ways."""

from __future__ import annotations

import itertools

import pytest

from bookbot_bt.drivers.interfaces import RUNNING, failed
from bookbot_bt.skills.locate_spine import LocateSpine
from bookbot_bt.skills.navigate import Navigate
from bookbot_bt.skills.scan_shelf import ScanShelf
from bookbot_bt.skills.support.books import ShelfBook
from bookbot_bt.skills.support.row_choice import resplit
from tests.skills.rig import Rig, Status, blackboard, put, shelf_of

# Ten books from shelf y +250 mm to -250 mm, 40 to 50 mm wide, with gaps.
SPANS = [(250 - 50 * i, 250 - 50 * i - 40 - (i % 3) * 3) for i in range(10)]


def scanned(rig: Rig, views: int, y_m: float = 0.0, **params: object) -> list[Status]:
    rig.books = shelf_of(SPANS)
    rig.base.pose = rig.base.pose.__class__(1.5 + y_m * 0.0, 0.65, 1.5707963267948966)
    root = rig.tree(ScanShelf("scan", {"shelf": "A1", "views": views, **params}))
    return rig.run(root)


def books() -> tuple[ShelfBook, ...]:
    found = blackboard("/shelf/books")
    assert isinstance(found, tuple)
    return found


def test_one_view_lists_the_books_in_view_left_to_right(rig: Rig) -> None:
    statuses = scanned(rig, views=1)
    assert statuses[-1] == Status.SUCCESS and set(statuses[:-1]) == {Status.RUNNING}
    found = books()
    whole = [b for b in found if not b.partial]
    # The camera at shelf y 0 sees +-130 mm: books 3..6 whole, 2 and 7 cut.
    assert [round(b.y_left_m * 1e3) for b in whole] == [100, 50, 0, -50]
    assert [b.y_center_m for b in found] == sorted((b.y_center_m for b in found), reverse=True)
    assert rig.laser.history[-1] is False and True in rig.laser.history


def test_three_views_merge_books_seen_twice_into_one(rig: Rig) -> None:
    assert scanned(rig, views=3, spacing_m=0.18)[-1] == Status.SUCCESS
    found = books()
    assert len(blackboard("/shelf/views")) == 3
    # Views at +180, 0, -180 mm see -310..+310 mm: all ten books, each once.
    assert len(found) == 10
    assert [round(b.y_left_m * 1e3) for b in found] == [left for left, _ in SPANS]
    assert all(not b.partial for b in found)
    assert max(b.seen for b in found) >= 2
    for a, b in itertools.pairwise(found):
        assert a.y_right_m > b.y_left_m


def test_navigate_then_scan_uses_the_shelf_navigate_reached(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    root = rig.tree(Navigate("nav", {"shelf": "A1"}), ScanShelf("scan", {}))
    assert rig.run(root)[-1] == Status.SUCCESS
    assert blackboard("/shelf/id") == "A1"
    assert blackboard("/fetch/attempts") is None


def test_a_scan_that_starts_an_attempt_counts_it(rig: Rig) -> None:
    for count in (1, 2):
        assert scanned(rig, views=1, attempt=True)[-1] == Status.SUCCESS
        assert blackboard("/fetch/attempts") == count


def test_no_books_is_a_failure(rig: Rig) -> None:
    rig.books = []
    rig.base.pose = rig.base.pose.__class__(1.5, 0.65, 1.5707963267948966)
    root = rig.tree(ScanShelf("scan", {"shelf": "A1"}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert "no book" in root.children[0].feedback_message


def test_camera_failure_is_a_failure_and_the_laser_ends_off(rig: Rig) -> None:
    rig.drivers.camera.fail = True  # type: ignore[attr-defined]
    assert scanned(rig, views=1)[-1] == Status.FAILURE
    assert rig.laser.on is False


def test_arm_failure_is_a_failure_with_its_reason(rig: Rig) -> None:
    rig.arm.script.next = [RUNNING, failed("joint j2 overload")]
    assert scanned(rig, views=2)[-1] == Status.FAILURE
    assert blackboard("/shelf/books") is None


def test_without_a_shelf_it_fails(rig: Rig) -> None:
    root = rig.tree(ScanShelf("scan", {}))
    assert rig.tick(root) == Status.FAILURE


def test_preemption_stops_the_arm_and_switches_the_laser_off(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    root = rig.tree(ScanShelf("scan", {"shelf": "A1"}))
    rig.arm.script.next = [RUNNING]
    assert rig.tick(root) == Status.RUNNING
    rig.laser.on = True
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1
    assert rig.laser.on is False


# -- locate_spine -------------------------------------------------------------------


@pytest.fixture
def shelf(rig: Rig) -> tuple[ShelfBook, ...]:
    assert scanned(rig, views=3)[-1] == Status.SUCCESS
    return books()


def locate(rig: Rig, **params: object) -> tuple[Status, LocateSpine]:
    node = LocateSpine("locate", params)
    root = rig.tree(node)
    return rig.tick(root), node


def test_by_index_counts_from_the_left(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    status, _ = locate(rig, by="index", book=2)
    assert status == Status.SUCCESS
    assert blackboard("/target/book") is shelf[2]
    assert blackboard("/target/index") == 2


def test_by_position_takes_the_book_spanning_it(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    status, _ = locate(rig, by="position", position_m=-0.07)
    assert status == Status.SUCCESS
    target = blackboard("/target/book")
    assert target.y_right_m <= -0.07 <= target.y_left_m


def test_by_position_in_a_wide_gap_fails(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    status, node = locate(rig, by="position", position_m=0.9, tolerance_m=0.01)
    assert status == Status.FAILURE
    assert "no book" in node.feedback_message


def test_by_column_takes_the_book_under_the_click(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    # The middle view looks at shelf y 0; image column cx is straight ahead.
    status, _ = locate(rig, by="column", column_px=256.0, view=1)
    assert status == Status.SUCCESS
    target = blackboard("/target/book")
    # Column 256 is about shelf y 0: the left edge of the book spanning 0 to -46 mm.
    assert round(target.y_left_m * 1e3) == 0


def test_index_beyond_the_books_fails(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    status, node = locate(rig, by="index", book=40)
    assert status == Status.FAILURE
    assert "40" in node.feedback_message


def test_retry_follows_the_earlier_target(rig: Rig, shelf: tuple[ShelfBook, ...]) -> None:
    put("/target/book", shelf[4])
    status, _ = locate(rig, by="index", book=0)
    assert status == Status.SUCCESS
    assert blackboard("/target/book") is shelf[4]


def test_without_a_scan_it_fails(rig: Rig) -> None:
    status, node = locate(rig)
    assert status == Status.FAILURE
    assert "scan_shelf" in node.feedback_message


def test_retry_without_overlap_falls_back_but_refuses_another_thickness(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    assert locate(rig, by="index", book=3)[0] == Status.SUCCESS
    first = blackboard("/target/first")
    assert first is shelf[3]
    # The target vanished (pushed deep); by index the choice now lands on another book.
    put("/target/book", shelf[9])  # a stale target that overlaps nothing of the new list
    rig.books = [b for i, b in enumerate(rig.books) if i != 9]
    rescan = rig.tree(ScanShelf("scan", {"shelf": "A1", "views": 3}))
    assert rig.run(rescan)[-1] == Status.SUCCESS
    status, node = locate(rig, by="index", book=1, thickness_tolerance_m=0.001)
    # book 1 is 43 mm wide, the first target 40 mm: not taken for it
    assert status == Status.FAILURE
    assert "not the same book" in node.feedback_message
    status, node = locate(rig, by="index", book=0, thickness_tolerance_m=0.001)
    assert status == Status.SUCCESS  # book 0 is 40 mm, like the first target
    assert blackboard("/target/first") is first


# -- a catalogue entry: an approximate position, maybe a thickness ----------------------


def test_by_catalogue_takes_the_book_of_its_thickness_within_the_window(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    # Books 40, 43 and 46 mm wide repeat; the catalogue says 46 mm, 120 mm off the truth.
    wanted = next(b for b in shelf if not b.partial and round(b.thickness_m * 1e3) == 46)
    given = wanted.y_center_m + 0.12
    status, _ = locate(rig, by="position", position_m=given, thickness_m=0.046)
    assert status == Status.SUCCESS
    assert blackboard("/target/book") is wanted
    # Without the thickness the nearest book to the (wrong) position is taken instead.
    put("/target/first", None)
    status, _ = locate(rig, by="position", position_m=given, follow=False)
    assert status == Status.SUCCESS and blackboard("/target/book") is not wanted


def test_by_catalogue_fails_when_no_book_there_has_its_thickness(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    status, node = locate(rig, by="position", position_m=0.0, thickness_m=0.020)
    assert status == Status.FAILURE
    assert "20 mm thick" in node.feedback_message and "seen there" in node.feedback_message


def test_a_scan_around_a_catalogue_position_moves_the_base_there_first(rig: Rig) -> None:
    statuses = scanned(rig, views=1, around=True, position_m=0.2)
    assert statuses[-1] == Status.SUCCESS
    moves = [arg for cmd, arg in rig.base.script.commands if cmd == "follow_path"]
    assert len(moves) == 1 and isinstance(moves[0], list)
    # A1 faces +y; its shelf y +0.2 is world x 1.3; the base keeps its distance (y 0.65).
    goal = moves[0][-1]
    assert goal.x == pytest.approx(1.3) and goal.y == pytest.approx(0.65)
    centres = [b.y_center_m for b in books() if not b.partial]
    assert min(centres) > 0.05  # the view looked around +0.2, not where the base stood


def test_a_scan_around_where_the_base_stands_does_not_move_it(rig: Rig) -> None:
    statuses = scanned(rig, views=1, around=True, position_m=0.03)
    assert statuses[-1] == Status.SUCCESS
    assert [cmd for cmd, _ in rig.base.script.commands] == []


def test_by_catalogue_row_tells_the_target_from_books_of_its_thickness(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    # Books 1, 4 and 7 are all 43 mm; the catalogue's row (40 43 46 40 [43] 46 40 43) fits
    # only book 4's neighbours to the end, though the position is nearer book 7.
    whole_books = [b for b in shelf if not b.partial]
    fours = [b for b in whole_books if round(b.thickness_m * 1e3) == 43]
    assert len(fours) >= 3
    target = whole_books[4]
    given = 0.5 * (target.y_center_m + whole_books[7].y_center_m) - 0.01
    row = [0.040, 0.043, 0.046, 0.040, 0.043, 0.046, 0.040, 0.043]
    status, node = locate(rig, by="position", position_m=given, thickness_m=0.043, follow=False)
    assert status == Status.SUCCESS and blackboard("/target/book") is whole_books[7]
    put("/target/first", None)
    status, node = locate(
        rig,
        by="position",
        position_m=given,
        thickness_m=0.043,
        row_m=row,
        row_index=4,
        follow=False,
    )
    assert status == Status.SUCCESS, node.feedback_message
    assert blackboard("/target/book") is target
    assert "row fit" in node.feedback_message
    assert blackboard("/target/row_m") == tuple(row)


def test_by_catalogue_row_refuses_a_window_where_nothing_fits(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    row = [0.012, 0.060, 0.043, 0.009, 0.055]
    status, node = locate(
        rig, by="position", position_m=0.0, thickness_m=0.043, row_m=row, row_index=2
    )
    assert status == Status.FAILURE
    assert "fits the catalogue's row" in node.feedback_message
    assert blackboard("/fetch/cause") == "lost"


def test_a_retry_after_a_press_keeps_the_pressed_book_when_the_row_does_not_fit(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    """The fingers pressed on a spine (cause "stall"): the fresh scan may not single the
    target out by the row (a book pushed back is seen differently); the book of the
    catalogue's thickness overlapping the earlier target is kept. After another cause
    (a wrong book held), the row must decide again."""
    row = [0.012, 0.060, 0.043, 0.009, 0.055]
    fours = [b for b in shelf if not b.partial and round(b.thickness_m * 1e3) == 43]
    earlier = min(fours, key=lambda b: abs(b.y_center_m))  # within the catalogue's window
    put("/target/book", earlier)
    put("/fetch/last_cause", "wrong_width")
    status, _ = locate(
        rig, by="position", position_m=0.0, thickness_m=0.043, row_m=row, row_index=2
    )
    assert status == Status.FAILURE
    put("/fetch/last_cause", "stall")
    status, node = locate(
        rig, by="position", position_m=0.0, thickness_m=0.043, row_m=row, row_index=2
    )
    assert status == Status.SUCCESS, node.feedback_message
    assert blackboard("/target/book") is earlier
    assert "pressed on" in node.feedback_message


def test_a_retry_after_a_press_does_not_take_a_book_that_only_touches_the_old_target(
    rig: Rig, shelf: tuple[ShelfBook, ...]
) -> None:
    """A press pushes a book back, not a width aside: a book of the catalogue's thickness
    that overlaps the earlier target by a sliver is its neighbour, never taken for it."""
    row = [0.012, 0.060, 0.043, 0.009, 0.055]
    fours = [b for b in shelf if not b.partial and round(b.thickness_m * 1e3) == 43]
    earlier = min(fours, key=lambda b: abs(b.y_center_m))
    # the earlier target: a span over the gap right of this book, 2 mm into it
    put("/target/book", resplit(earlier, earlier.y_right_m + 0.002, earlier.y_right_m - 0.004))
    put("/fetch/last_cause", "stall")
    status, node = locate(
        rig, by="position", position_m=0.0, thickness_m=0.043, row_m=row, row_index=2
    )
    assert status == Status.FAILURE, node.feedback_message
    assert blackboard("/fetch/cause") == "lost"
