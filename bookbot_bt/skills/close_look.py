"""`close_look`: measure the target again from in front of it, just before committing."""

from __future__ import annotations

from collections.abc import Generator

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES
from bookbot_bt.skills.support.balance import CUT_KEY
from bookbot_bt.skills.support.books import ShelfBook, fused, same_book, whole
from bookbot_bt.skills.support.causes import CAUSE_WRITES, fail
from bookbot_bt.skills.support.held import EXPECTED_KEY
from bookbot_bt.skills.support.row import AROUND_KEY
from bookbot_bt.skills.support.scan import ScanningSkill
from bookbot_bt.skills.support.steps import SkillFailed, Steps


class CloseLook(ScanningSkill):
    """Look at the chosen target from ``distance_m`` straight in front of it and replace
    its pose-feature with the fresh observation.

    The survey saw the target from farther away and perhaps near the image's edge; this
    look, with the target in the middle of the image and the arm where the extraction
    starts from, measures its edges, depth and lean again (relative to the camera on the
    hand, so the arm's own errors at this pose cancel), and the plan is made from it.
    Among the books seen overlapping the target, the one overlapping most of those of the
    catalogue's thickness (when it gives one), or of all, is taken. FAILURE when none is there
    (the target was pushed, or the scan took two books for one) or none has the
    catalogue's thickness.
    """

    spec = SkillSpec(
        name="close_look",
        description="Measure the chosen target again from straight in front of it.",
        params={
            "distance_m": Param(
                float, 0.25, unit="m", low=0.15, high=0.4, description="camera to spines"
            ),
            "settle_s": Param(
                float, 0.05, unit="s", low=0.0, high=1.0, description="wait after a laser switch"
            ),
            "thickness_slack_m": Param(
                float,
                0.004,
                unit="m",
                low=0.0,
                high=0.03,
                description="a book matches the catalogue's thickness within this (plus 8 %)",
            ),
            "looks": Param(
                int,
                2,
                low=1,
                high=5,
                description="views from in front of the target, ``spread_s`` apart; the"
                " target's place is the mean of these and the scan's view",
            ),
            "spread_s": Param(
                float,
                1.0,
                unit="s",
                low=0.0,
                high=5.0,
                description="time between the looks (the hand's wavering averages out over"
                " views seconds apart)",
            ),
            "fuse": Param(
                bool,
                True,
                description="plan from the mean of the views (false: from this look's alone)",
            ),
            "keep_scan": Param(
                bool,
                True,
                description="when this look sees no book of the target's thickness there, keep"
                " the scan's observation (false: fail, cause lost)",
            ),
        },
        reads={
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
            EXPECTED_KEY: "the catalogue's thickness (m; 0 = none)",
        },
        writes={
            "/target/book": "the target, measured again (skills.support.books.ShelfBook)",
            AROUND_KEY: "the books this look saw whole, left to right (the target among them)",
            CUT_KEY: "the books this look saw cut by its image's border",
            **WORK_WRITES,
            **CAUSE_WRITES,
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        target = self.read("/target/book")
        if not isinstance(target, ShelfBook):
            raise SkillFailed("no target book on the blackboard (locate_spine first)")
        shot = yield from self.look_again(target.y_center_m)
        here = [b for b in shot.books if not b.partial and b.overlap_m(target) > 0.0]
        if not here:
            raise fail(self, "lost", f"no book seen where the target was ({target.describe()})")
        expected = float(self.read(EXPECTED_KEY, 0.0) or 0.0)
        slack = float(self.params["thickness_slack_m"])
        note = ""
        if expected > 0.0:
            fits = [b for b in here if abs(b.thickness_m - expected) <= slack + 0.08 * expected]
            if not fits:
                # the scan's own measurement of the target (found by the catalogue's row,
                # perhaps a few millimetres off the catalogue's thickness) may still be seen
                fits = [b for b in here if abs(b.thickness_m - target.thickness_m) <= slack]
            if fits:
                # the same book as the scan's target first (the row match chose it by its
                # neighbours); a flush neighbour of nearly the catalogue's thickness that
                # overlaps the target's span a little is another book
                chosen = max(
                    fits, key=lambda b: (b.overlap_m(target), -abs(b.thickness_m - expected))
                )
            elif bool(self.params["keep_scan"]):
                # this look saw the spines differently (a seam missed or found); the scan's
                # observation stands, measured from farther off
                seen = ", ".join(f"{b.thickness_m * 1e3:.1f}" for b in here)
                chosen, note = target, f" (this look saw {seen} mm there: the scan's kept)"
            else:
                seen = ", ".join(f"{b.thickness_m * 1e3:.1f}" for b in here)
                raise fail(
                    self,
                    "lost",
                    f"no book {expected * 1e3:.0f} mm thick where the target was (seen: {seen} mm)",
                )
        else:
            chosen = max(here, key=lambda b: b.overlap_m(target))
        again: list[ShelfBook] = []
        scan: list[ShelfBook] = []
        measured = chosen
        if bool(self.params["fuse"]):
            again = yield from self._again(target.y_center_m, chosen)
            scan = [target] if self._same(target, chosen) else []
            chosen = fused(chosen, [*again, *scan])
        self.write("/target/book", chosen)
        # the row as this look saw it, for verify_taken to compare with after the extraction
        self.write(AROUND_KEY, tuple(sorted(whole(shot.books), key=lambda b: -b.y_center_m)))
        self.write(CUT_KEY, tuple(b for b in shot.books if b.partial))
        shift_mm = (chosen.y_center_m - target.y_center_m) * 1e3
        mean_mm = (chosen.y_center_m - measured.y_center_m) * 1e3
        self.feedback_message = (
            f"target {chosen.describe()} ({shift_mm:+.1f} mm from the scan's; the mean of"
            f" {1 + len(again) + len(scan)} views, {mean_mm:+.1f} mm from this look's){note}"
        )

    def _same(self, a: ShelfBook, b: ShelfBook) -> bool:
        """Whether two observations are of one book: their spans overlap by half and their
        thicknesses agree within ``thickness_slack_m``."""
        slack = float(self.params["thickness_slack_m"])
        return same_book(a, b) and abs(a.thickness_m - b.thickness_m) <= slack

    def _again(self, y_m: float, chosen: ShelfBook) -> Generator[None, None, list[ShelfBook]]:
        """The target in ``looks - 1`` more views from here, ``spread_s`` apart (a view
        that sees it split or merged gives nothing)."""
        out: list[ShelfBook] = []
        for _ in range(int(self.params["looks"]) - 1):
            yield from self.wait_s(float(self.params["spread_s"]))
            shot = yield from self.look_again(y_m)
            same = [b for b in shot.books if not b.partial and self._same(b, chosen)]
            if same:
                out.append(max(same, key=lambda b: b.overlap_m(chosen)))
        return out
