"""`look_for_tipped`: after a failed attempt, look whether a book around the target tipped."""

from __future__ import annotations

import math
from collections.abc import Sequence

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES
from bookbot_bt.skills.support.books import ShelfBook, whole
from bookbot_bt.skills.support.causes import CAUSE_KEY, CAUSE_WRITES
from bookbot_bt.skills.support.row import AROUND_KEY
from bookbot_bt.skills.support.scan import ScanningSkill
from bookbot_bt.skills.support.steps import Steps

#: Blackboard key of how many books the last look found tipped.
TIPPED_KEY = "/fetch/tipped"


def tipped_books(
    before: Sequence[ShelfBook], now: Sequence[ShelfBook], lean_rad: float
) -> list[tuple[ShelfBook, ShelfBook]]:
    """The books of ``before`` whose lean changed by more than ``lean_rad`` in ``now``.

    The two looks are registered first by the median shift of the books seen in both (the
    hand wavers by millimetres between them); each book of ``before`` is then the book of
    ``now`` whose centre is nearest, if within half its width. A book not found again is
    not judged (perception may merge or split spines): only a measured lean counts.
    Returns (before, now) pairs.
    """
    seen = [book for book in now if not book.partial]
    if not seen:
        return []

    def nearest(book: ShelfBook, shift_m: float) -> ShelfBook | None:
        best = min(seen, key=lambda other: abs(other.y_center_m - shift_m - book.y_center_m))
        off_m = abs(best.y_center_m - shift_m - book.y_center_m)
        return best if off_m <= 0.5 * max(book.width_m, 1e-3) else None

    shifts = sorted(
        found.y_center_m - book.y_center_m
        for book in before
        if (found := nearest(book, 0.0)) is not None
    )
    shift_m = shifts[len(shifts) // 2] if shifts else 0.0
    pairs = []
    for book in before:
        found = nearest(book, shift_m)
        if found is not None and abs(found.lean - book.lean) > lean_rad:
            pairs.append((book, found))
    return pairs


class LookForTipped(ScanningSkill):
    """Look at the target's place again from where the close look stood, and compare the
    books seen with the ones the close look saw before the attempt (``/target/around``),
    counting the ones that tipped on ``/fetch/tipped``.

    A book whose lean changed by more than ``lean_rad`` (a finger or the pull tipped it, or
    it fell into the gap) makes the attempt's cause "tipped", so that the recovery re-plans
    from a fresh scan instead of the old target's pose (none tipped: the cause is left as
    it was, and the feedback says which moved and how far). Needs the hand
    clear of the shelf (after `back_off`). FAILURE only when it cannot look.
    """

    spec = SkillSpec(
        name="look_for_tipped",
        description="Look again at the target's place: did a book there tip over?",
        params={
            "lean_rad": Param(
                float,
                math.radians(5.0),
                unit="rad",
                low=0.01,
                high=0.8,
                description="a lean changed by more than this is a tipped book",
            ),
            "distance_m": Param(
                float, 0.25, unit="m", low=0.15, high=0.4, description="camera to spines"
            ),
            "settle_s": Param(
                float, 0.05, unit="s", low=0.0, high=1.0, description="wait after a laser switch"
            ),
            "look": Param(
                bool,
                True,
                description="false: do not look (nothing is found tipped; fetch_book's default,"
                " docs/skills.md)",
            ),
        },
        reads={
            "/target/book": "the target's pose-feature",
            AROUND_KEY: "the books the close look saw around the target, before the attempt",
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
        },
        writes={
            TIPPED_KEY: "how many books around the target tipped (0 = none)",
            **CAUSE_WRITES,
            **WORK_WRITES,
        },
        types={TIPPED_KEY: int},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        self.write(TIPPED_KEY, 0)
        target = self.read("/target/book")
        before = tuple(self.read(AROUND_KEY, ()) or ())
        if not bool(self.params["look"]):
            self.feedback_message = "not looked (look: false)"
            return
        if not isinstance(target, ShelfBook) or not before:
            self.feedback_message = "no earlier look to compare with"
            return
        shot = yield from self.look_again(target.y_center_m)
        pairs = tipped_books(before, whole(shot.books), float(self.params["lean_rad"]))
        self.write(TIPPED_KEY, len(pairs))
        if not pairs:
            self.feedback_message = f"none of {len(before)} books tipped"
            return
        self.write(CAUSE_KEY, "tipped")
        self.feedback_message = "tipped: " + "; ".join(
            f"y {now.y_center_m * 1e3:+.0f} mm from {math.degrees(was.lean):+.0f} "
            f"to {math.degrees(now.lean):+.0f} deg"
            for was, now in pairs
        )
