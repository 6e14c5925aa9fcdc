"""`verify_taken`: look again: the right book is in the hand and gone from the shelf."""

from __future__ import annotations

import numpy as np

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES
from bookbot_bt.skills.support.balance import CUT_KEY, balance, common_span
from bookbot_bt.skills.support.books import ShelfBook, View, same_book, whole
from bookbot_bt.skills.support.causes import CAUSE_WRITES, REJECTED_KEY, fail
from bookbot_bt.skills.support.context import sensor_model
from bookbot_bt.skills.support.held import EXPECTED_KEY, check_held
from bookbot_bt.skills.support.row import AROUND_KEY
from bookbot_bt.skills.support.scan import ScanningSkill
from bookbot_bt.skills.support.steps import SkillFailed, Steps


class VerifyTaken(ScanningSkill):
    """The check the paper's conclusion asks for, after the extraction.

    SUCCESS only if (1) the gripper holds an object whose width is the target's
    thickness within ``tolerance_m``, (2) a new view of the place where the book
    stood finds no book there of that thickness (it is not still on the shelf, pushed
    or left standing while a neighbour came out), and (3) with ``balance``, no more
    thickness left the books around the target than the fingers hold (no second book
    came out stuck to it: `bookbot_bt.skills.support.balance`). A look that gives no
    evidence (it did not find the row around the target again, so the balance cannot be
    weighed) proves nothing: the skill looks again (``evidence_looks``) and, still without
    evidence, fails (cause "unverified"), rather than pass a stack it could not see.
    """

    spec = SkillSpec(
        name="verify_taken",
        description="Check the gripper holds the book's thickness and the book left the shelf.",
        params={
            "tolerance_m": Param(
                float,
                0.004,
                unit="m",
                low=0.0,
                high=0.02,
                description="held width against the measured thickness",
            ),
            "catalogue_tolerance_m": Param(
                float,
                0.003,
                unit="m",
                low=0.0,
                high=0.02,
                description="held width against the catalogue's thickness, when it gives one",
            ),
            "look": Param(bool, True, description="look at the shelf again (check 2)"),
            "neighbours": Param(
                bool,
                False,
                description="also check that the target's neighbours still stand (a stack);"
                " off: books that tip over when the target leaves look like a stack",
            ),
            "balance": Param(
                bool,
                True,
                description="also weigh the row: the thickness that left the books around the"
                " target beyond the width held is a second book (a stack)",
            ),
            "stack_share": Param(
                float,
                0.6,
                low=0.1,
                high=1.0,
                description="a stack: more than this share of the thinner neighbour left"
                " beyond the width held",
            ),
            "stack_least_m": Param(
                float,
                0.005,
                unit="m",
                low=0.0,
                high=0.05,
                description="... and at least this much",
            ),
            "upright_rad": Param(
                float,
                0.026,
                unit="rad",
                low=0.0,
                high=0.5,
                description="a neighbour leaning toward the target by more than this rested on it",
            ),
            "pushed_m": Param(
                float,
                0.012,
                unit="m",
                low=0.0,
                high=0.05,
                description="a neighbour may have been pushed this far aside by a finger",
            ),
            "shift_m": Param(
                float,
                0.006,
                unit="m",
                low=0.0,
                high=0.05,
                description="a book seen before is found again within this of where it stood",
            ),
            "evidence_looks": Param(
                int,
                1,
                low=0,
                high=3,
                description="more looks when one gives no evidence (the row around the target"
                " not found again, the balance not weighed); still none: fail (unverified)",
            ),
            "require_evidence": Param(
                bool,
                True,
                description="fail when no look could weigh the balance (false: pass on the"
                " width and the place alone, as before)",
            ),
            "spread_s": Param(
                float,
                1.0,
                unit="s",
                low=0.0,
                high=5.0,
                description="wait before a look again (the hand's wavering and the frame's"
                " noise change)",
            ),
            "check": Param(
                bool, True, description="false: check nothing, only report (a baseline's run)"
            ),
            "distance_m": Param(
                float, 0.25, unit="m", low=0.15, high=0.4, description="camera to spines"
            ),
            "settle_s": Param(
                float, 0.05, unit="s", low=0.0, high=1.0, description="wait after a laser switch"
            ),
        },
        reads={
            "/target/book": "the target's pose-feature",
            EXPECTED_KEY: "the catalogue's thickness (m; 0 = none)",
            AROUND_KEY: "the books seen around the target before the extraction",
            CUT_KEY: "the books that view saw cut by its image's border",
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
            "/target/index": "the target's index from the left",
            "/fetch/attempts": "the attempts so far",
            "/nav/arrived_s": "when the base reached the shelf",
        },
        writes={
            "/fetch/verified_s": "clock time the book was verified",
            "/fetch/verify": "what the check found (a one-line report)",
            "/result/summary": "the run's result line: which book, attempts, pick time",
            **CAUSE_WRITES,
            REJECTED_KEY: "the books that proved not to be the target",
            **WORK_WRITES,
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        book = self.read("/target/book")
        if not isinstance(book, ShelfBook):
            raise SkillFailed("no target book on the blackboard (locate_spine first)")
        gripper = self.drivers.gripper
        width_m = float(gripper.width())
        if not bool(self.params["check"]):
            self._done(book, width_m, "not checked")
            return
        if not gripper.holding():
            self._report("dropped", f"the gripper holds nothing (width {width_m * 1e3:.1f} mm)")
        wrong = check_held(self, book, width_m)
        if wrong:
            self._report("wrong_width", wrong)
        shelf = self.read("/shelf/id")
        board = self.read("/shelf/board")
        if bool(self.params["look"]):
            if shelf is None or board is None:
                raise SkillFailed("no scanned shelf on the blackboard (scan_shelf first)")
            around = tuple(self.read(AROUND_KEY, ()) or ())
            found = ""
            for look in range(1 + int(self.params["evidence_looks"])):
                if look > 0:
                    yield from self.wait_s(float(self.params["spread_s"]))
                shot = yield from self.look(
                    str(shelf),
                    int(board),
                    book.y_center_m,
                    float(self.params["distance_m"]),
                    float(self.params["settle_s"]),
                )
                self._still_there(shot.books, book)
                if len(around) >= 2 and bool(self.params["neighbours"]):
                    self._check_around(shot.books, book, around, width_m)
                if not bool(self.params["balance"]):
                    break
                found = self._weigh(shot.books, shot.view, book, around, width_m)
                if found:
                    break
            if bool(self.params["balance"]) and bool(self.params["require_evidence"]) and not found:
                self._report(
                    "unverified",
                    f"no evidence: {1 + int(self.params['evidence_looks'])} looks after the"
                    f" extraction did not find the row around the target again ({len(around)}"
                    f" books seen around it before, {len(shot.books)} now): the balance"
                    " cannot be weighed",
                )
            self._done(book, width_m, f"holding {width_m * 1e3:.1f} mm; the place is empty{found}")
            return
        self._done(book, width_m, f"holding {width_m * 1e3:.1f} mm; the place is empty")

    def _still_there(self, seen: tuple[ShelfBook, ...], book: ShelfBook) -> None:
        """The attempt fails when a book of the target's thickness still stands at its place."""
        still = [
            b
            for b in seen
            if same_book(b, book)
            and abs(b.thickness_m - book.thickness_m) <= float(self.params["tolerance_m"])
        ]
        if still:
            self._report("still_there", f"the book is still on the shelf ({still[0].describe()})")

    def _weigh(
        self,
        seen: tuple[ShelfBook, ...],
        view: View,
        book: ShelfBook,
        around: tuple[ShelfBook, ...],
        width_m: float,
    ) -> str:
        """The thickness balance of the books around the target (skills.support.balance):
        the attempt fails when more left the row than the fingers hold. Returns what was
        weighed ("" when the views share too little: no evidence)."""
        if len(around) < 2:
            return ""
        sensor = sensor_model(self.config)
        fx, width_px = float(sensor.camera_matrix[0, 0]), int(sensor.image_size[0])
        depth = float(book.pose.spine_x)
        span = common_span(around[0].view, view, depth, fx, width_px)
        cut = tuple(b for b in (self.read(CUT_KEY, ()) or ()) if isinstance(b, ShelfBook))
        weighed = balance(around, seen, book, width_m, span, cut)
        if weighed is None:
            return ""
        if weighed.stack(float(self.params["stack_share"]), float(self.params["stack_least_m"])):
            self._report(
                "wrong_width",
                f"{weighed.unheld_m * 1e3:.0f} mm of books left the row beyond the"
                f" {width_m * 1e3:.1f} mm held ({weighed.before_m * 1e3:.0f} mm stood around"
                f" the target, {weighed.after_m * 1e3:.0f} mm stand now): two books were taken",
            )
        return (
            f" ({weighed.before_m * 1e3:.0f} mm stood around it, {weighed.after_m * 1e3:.0f} mm"
            " stand now)"
        )

    def _check_around(
        self,
        seen: tuple[ShelfBook, ...],
        book: ShelfBook,
        around: tuple[ShelfBook, ...],
        width_m: float,
    ) -> None:
        """A neighbour that came out with the target (a stack), or was taken instead of it
        (the target moved into its place): the close look saw the books around the target
        from this same place, so each of them should be found again where it stood. The
        attempt fails when a neighbour is not, while the neighbour on the target's other
        side is, and the book beyond it when one was seen (the shelf around was not
        disturbed: books that fell into the gap, or that perception missed beside a fallen
        one, and a neighbour that leaned on the target, are no evidence).
        """
        before = sorted(around, key=lambda b: -b.y_center_m)
        t = min(range(len(before)), key=lambda i: abs(before[i].y_center_m - book.y_center_m))
        after = whole(seen)
        shift = float(self.params["shift_m"])
        slack = float(self.params["tolerance_m"])

        def fits(pre: ShelfBook, post: ShelfBook) -> bool:
            return abs(post.thickness_m - pre.thickness_m) <= slack + 0.05 * pre.thickness_m

        # The two views were taken seconds apart by a wavering hand: register them by the
        # median displacement of the books that match (the target's excluded)
        moves = []
        for i, pre in enumerate(before):
            near = [p for p in after if fits(pre, p) and abs(p.y_center_m - pre.y_center_m) < 0.02]
            if i != t and near:
                nearest = min(near, key=lambda p: abs(p.y_center_m - pre.y_center_m))
                moves.append(nearest.y_center_m - pre.y_center_m)
        offset = float(np.median(moves)) if moves else 0.0
        away = float(self.params["pushed_m"])

        def covered(low: float, high: float) -> float:
            """The share of [low, high] (shelf y) that books seen now cover."""
            spans = sorted((max(low, p.y_right_m), min(high, p.y_left_m)) for p in after)
            total, reach = 0.0, low
            for a, b in spans:
                a = max(a, reach)
                if b > a:
                    total, reach = total + b - a, b
            return total / max(high - low, 1e-6)

        def found(i: int, toward_m: float = 0.0, *, strict: bool) -> bool | None:
            """Book ``i`` seen before is seen again, where it stood (pushed aside by up to
            ``pushed_m``) or moved by up to ``toward_m`` toward the target's place: as a
            book of its thickness (``strict``), or as books filling its span (perception may
            split or merge spines)."""
            if not 0 <= i < len(before):
                return None  # not seen before: no evidence
            pre = before[i]
            toward = 1.0 if i > t else -1.0  # the target's place is toward +y of a right one
            low, high = -shift - away, shift + toward_m
            if strict:
                return any(
                    fits(pre, p)
                    and low <= (p.y_center_m - offset - pre.y_center_m) * toward <= high
                    for p in after
                )
            for moved in np.arange(low, high + 1e-9, 0.002):
                dy = offset + toward * float(moved)
                if covered(pre.y_right_m + dy, pre.y_left_m + dy) >= 0.7:
                    return True
            return False

        upright = float(self.params["upright_rad"])
        for step, side in ((-1, "left"), (1, "right")):
            if not 0 <= t + step < len(before):
                continue
            # a neighbour that leaned on the target (top toward it: + lean for the right
            # one) lost its prop when the target came out and fell into the gap: its spine
            # is seen up to the target's thickness nearer the place
            leaned = step * before[t + step].lean > upright
            # the fingers held the target and that neighbour's span together: perception
            # had split one book in two
            pair = (before[t], before[t + step])
            span_m = max(b.y_left_m for b in pair) - min(b.y_right_m for b in pair)
            if abs(span_m - width_m) <= slack:
                continue
            fall_m = book.thickness_m if leaned else 0.0
            neighbour = found(t + step, fall_m, strict=False)
            beyond, other = found(t + 2 * step, strict=True), found(t - step, strict=True)
            if neighbour is False and beyond is not False and other is True:
                gone = before[t + step]
                self._report(
                    "wrong_width",
                    f"the {side} neighbour ({gone.describe()}) left the shelf too, while the"
                    " books around stand where they stood: two books were taken",
                )

    def _done(self, book: ShelfBook, width_m: float, found: str) -> None:
        shelf, board = self.read("/shelf/id"), self.read("/shelf/board")
        self.write("/fetch/verify", found)
        now_s = self.clock.now()
        self.write("/fetch/verified_s", now_s)
        attempts = int(self.read("/fetch/attempts", 0) or 0)
        arrived_s = self.read("/nav/arrived_s")
        picked = f", picked in {now_s - float(arrived_s):.1f} s" if arrived_s is not None else ""
        how = "verified in the hand" if bool(self.params["check"]) else "taken, not checked,"
        self.write(
            "/result/summary",
            f"book {self.read('/target/index', '?')} of {shelf}/{board} ({book.describe()})"
            f" {how} after {attempts} attempt{'s' if attempts != 1 else ''}{picked}",
        )
        self.feedback_message = (
            "verified: the book is in the hand" if bool(self.params["check"]) else found
        )

    def _report(self, cause: str, message: str) -> None:
        self.write("/fetch/verify", message)
        raise fail(self, cause, message)
