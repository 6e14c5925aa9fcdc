"""`scan_shelf`: look at a shelf from several views and list its books in the shelf frame."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES
from bookbot_bt.skills.support.books import ShelfBook, View, merge, whole
from bookbot_bt.skills.support.causes import CAUSE_KEY, CAUSE_WRITES, LAST_CAUSE_KEY
from bookbot_bt.skills.support.context import sensor_model
from bookbot_bt.skills.support.register import registered
from bookbot_bt.skills.support.scan import ScanningSkill, cut_at_border
from bookbot_bt.skills.support.steps import SkillFailed, Steps

#: With move_base, the base stands within this of each view's place (m).
VIEW_REACH_M = 0.01


class ScanShelf(ScanningSkill):
    """Survey a board: per view the scan pose, a laser-on and a laser-off frame, the books.

    The views are spaced ``spacing_m`` apart along the shelf, centred on where the base
    stands (plus ``offset_m``); with ``closer_m`` each place is also looked at from nearer,
    since a boundary between touching books missed from one distance is often seen from
    another. The books are merged into one list in the board's shelf frame, left to
    right; a book seen in two views is one book, and a split beats a missed boundary.
    With ``around`` the views are centred on ``position_m`` (a catalogue's) instead, and the
    base first drives along the aisle to stand in front of it when it is farther than
    ``reach_m`` (so a target the catalogue places anywhere on the board is in view).
    Each view is registered on the books already listed before it is merged (the hand's
    wavering displaces views by millimetres: `skills.support.register`). A book whose
    edge lies at an image's side may be cut there, so that view's observation counts as
    partial (`cut_at_border`); a book seen whole and read alike in several views has the
    mean of their thicknesses, each weighted by its weaker boundary's confidence
    (`skills.support.books.merge`).
    With ``move_base`` the base stands in front of every view in turn: a view beside the
    base turns the whole arm toward its place, which brings the stowed fingers within a
    few centimetres of the spines of a full row.
    FAILURE when no book is found at all, or when a device, the planner or perception
    fails.
    """

    spec = SkillSpec(
        name="scan_shelf",
        description="Survey a shelf board from several views; merge the books into one list.",
        params={
            "shelf": Param(str, "", description="shelf id ('' = where navigate brought us)"),
            "board": Param(int, 0, low=0, high=20, description="board index, 0 = lowest"),
            "views": Param(int, 1, low=1, high=15, description="number of views along the shelf"),
            "spacing_m": Param(
                float, 0.18, unit="m", low=0.02, high=0.5, description="distance between views"
            ),
            "offset_m": Param(
                float,
                0.0,
                unit="m",
                low=-2.0,
                high=2.0,
                description="centre of the views relative to the base (shelf y, + = left)",
            ),
            "distance_m": Param(
                float, 0.25, unit="m", low=0.15, high=0.4, description="camera to spines"
            ),
            "closer_m": Param(
                float,
                0.0,
                unit="m",
                low=0.0,
                high=0.4,
                description="also look from this distance at each view (0 = no second look)",
            ),
            "settle_s": Param(
                float, 0.05, unit="s", low=0.0, high=1.0, description="wait after a laser switch"
            ),
            "attempt": Param(bool, False, description="this scan starts a fetch attempt: count it"),
            "around": Param(
                bool, False, description="centre the views on position_m instead of the base"
            ),
            "position_m": Param(
                float,
                0.0,
                unit="m",
                low=-2.0,
                high=2.0,
                description="with around: the shelf y to look at (a catalogue's position)",
            ),
            "move_base": Param(
                bool,
                False,
                description="stand in front of each view (no sideways turn of the camera)",
            ),
            "reach_m": Param(
                float,
                0.06,
                unit="m",
                low=0.0,
                high=1.0,
                description="with around: move the base first when it stands farther off",
            ),
        },
        reads={"/nav/shelf": "the shelf the base stands at"},
        writes={
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
            "/shelf/books": "the merged books, left to right (skills.support.books.ShelfBook)",
            "/shelf/views": "the views taken (bookbot_bt.skills.support.books.View)",
            "/fetch/attempts": "fetch attempts started in this run (scans with attempt: true)",
            **CAUSE_WRITES,
            LAST_CAUSE_KEY: "why the previous attempt failed (kept when an attempt starts)",
            **WORK_WRITES,
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        if bool(self.params["attempt"]):
            self.write("/fetch/attempts", int(self.read("/fetch/attempts", 0) or 0) + 1)
            self.write(LAST_CAUSE_KEY, str(self.read(CAUSE_KEY, "") or ""))
            self.write(CAUSE_KEY, "")
        shelf = str(self.params["shelf"]) or str(self.read("/nav/shelf", "") or "")
        if not shelf:
            raise SkillFailed("no shelf given and navigate has not brought us to one")
        board = int(self.params["board"])
        count = int(self.params["views"])
        spacing = float(self.params["spacing_m"])
        around = float(self.params["position_m"])
        if bool(self.params["around"]):
            yield from self.stand_before(shelf, around, float(self.params["reach_m"]))
            centre = around + float(self.params["offset_m"])
        else:
            centre = self.base_shelf_y_m(shelf) + float(self.params["offset_m"])
        # Left to right, as books are listed.
        aims = [centre + spacing * (0.5 * (count - 1) - i) for i in range(count)]
        books: tuple[ShelfBook, ...] = ()
        views: list[View] = []
        width_px = float(sensor_model(self.config).image_size[0])
        distances = [float(self.params["distance_m"])]
        if float(self.params["closer_m"]) > 0.0:
            distances.append(float(self.params["closer_m"]))
        for i, y_m in enumerate(aims):
            if bool(self.params["move_base"]):
                yield from self.stand_before(shelf, y_m, VIEW_REACH_M)
            for distance_m in distances:
                shot = yield from self.look(
                    shelf, board, y_m, distance_m, float(self.params["settle_s"])
                )
                views.append(shot.view)
                seen = cut_at_border(shot.books, width_px)
                books = merge(books, registered(books, seen))
            self.feedback_message = f"view {i + 1}/{count}: {len(books)} books so far"
        self.write("/shelf/id", shelf)
        self.write("/shelf/board", board)
        self.write("/shelf/views", tuple(views))
        self.write("/shelf/books", books)
        if not books:
            raise SkillFailed(f"no book found on shelf {shelf} board {board}")
        self.feedback_message = (
            f"{len(books)} books on {shelf}/{board} ({len(whole(books))} whole)"
            f" in {count} view{'s' if count > 1 else ''}"
        )
