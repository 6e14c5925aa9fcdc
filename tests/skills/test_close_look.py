"""close_look: which of the books seen where the target was is taken."""

from __future__ import annotations

import math

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.skills.close_look import CloseLook
from bookbot_bt.skills.locate_spine import LocateSpine
from bookbot_bt.skills.scan_shelf import ScanShelf
from bookbot_bt.skills.support.books import ShelfBook
from tests.skills.rig import Rig, Status, blackboard, put, shelf_of

# the target (index 2) is 30 mm thick; its right neighbour 32 mm
SPANS = [(110, 75), (70, 35), (15, -15), (-20, -52), (-57, -90)]


def _scanned(rig: Rig) -> ShelfBook:
    rig.books = shelf_of(SPANS)
    rig.base.pose = Pose2D(1.5, 0.65, math.pi / 2)  # in front of shelf A1's middle
    root = rig.tree(
        ScanShelf("scan", {"shelf": "A1"}), LocateSpine("locate", {"by": "index", "book": 2})
    )
    assert rig.run(root)[-1] == Status.SUCCESS
    target = blackboard("/target/book")
    assert isinstance(target, ShelfBook)
    return target


def test_the_same_book_is_taken_before_a_flush_neighbour_nearer_the_catalogue(rig: Rig) -> None:
    target = _scanned(rig)
    # the hand wavered 8 mm between the scan and the look: the 32 mm neighbour now overlaps
    # the target's span by 3 mm; the catalogue says 31.5 mm, which both books fit
    for book in rig.books:
        book.y_left_m += 0.008
        book.y_right_m += 0.008
    put("/target/expected_m", 0.0315)
    assert rig.run(rig.tree(CloseLook("look", {"fuse": False})))[-1] == Status.SUCCESS
    chosen = blackboard("/target/book")
    assert isinstance(chosen, ShelfBook)
    assert abs(chosen.thickness_m - 0.030) < 1e-3  # the target, not the neighbour
    assert chosen.overlap_m(target) > 0.02
