"""`locate_spine`: pick the target book from the scanned list and give its pose-feature."""

from __future__ import annotations

import math
from collections.abc import Sequence

import py_trees

from bookbot_bt.errors import BookbotError
from bookbot_bt.skills.base import Skill
from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.books import ShelfBook, View, same_book, whole
from bookbot_bt.skills.support.causes import (
    CAUSE_KEY,
    CAUSE_WRITES,
    LAST_CAUSE_KEY,
    REJECTED_KEY,
)
from bookbot_bt.skills.support.context import library_map, sensor_model
from bookbot_bt.skills.support.held import EXPECTED_KEY
from bookbot_bt.skills.support.row import ROW_INDEX_KEY, ROW_KEY
from bookbot_bt.skills.support.row_choice import RowRule, choose

#: A book whose middle is this far beyond a board's end is on the next shelf (m): the map's
#: shelf may be a few millimetres off.
END_SLACK_M = 0.02


class LocateSpine(Skill):
    """Choose the target book: by index from the left, by shelf position, or by column.

    ``by: index`` counts the books seen whole, from the left (0 = leftmost). ``by:
    position`` takes a catalogue entry: the position may be off by up to ``tolerance_m``
    (0.15 m, as a library's catalogue is), so among the books within that of
    ``position_m`` it takes the one nearest the catalogue's ``thickness_m`` (to the half
    millimetre; the nearest to the position among equals), or the nearest book when no
    thickness is given. With the catalogue's row (``row_m``: the thicknesses of the books
    around the target in call-number order, left to right, the target's at ``row_index``),
    the candidates of the catalogue's thickness are told apart by how well the row of
    books seen around each matches the catalogue's (`bookbot_bt.skills.support.row`).
    ``by: column`` takes
    the book under image column ``column_px`` of a view (what a remote user clicks). On
    a retry (``follow``), when an earlier attempt chose a target, the book that overlaps
    it most is taken again, since a failed attempt may have pushed books and shifted
    their count; and whatever is taken on a retry must measure the first choice's
    thickness, so a neighbour that moved into the target's place is never taken for it.
    """

    spec = SkillSpec(
        name="locate_spine",
        description="Choose the target book (index, shelf position or image column).",
        params={
            "by": Param(
                str, "index", choices=("index", "position", "column"), description="how to choose"
            ),
            "book": Param(int, 0, low=0, high=200, description="index from the left (by: index)"),
            "position_m": Param(
                float, 0.0, unit="m", low=-2.0, high=2.0, description="shelf y (by: position)"
            ),
            "column_px": Param(
                float, 256.0, unit="px", low=0.0, high=4096.0, description="column (by: column)"
            ),
            "view": Param(
                int, -1, low=-1, high=15, description="view of the column (-1 = the middle one)"
            ),
            "tolerance_m": Param(
                float,
                0.15,
                unit="m",
                low=0.0,
                high=1.0,
                description="by: position: how far off the catalogue's position may be",
            ),
            "thickness_m": Param(
                float,
                0.0,
                unit="m",
                low=0.0,
                high=0.1,
                description="the catalogue's thickness of the book (0 = unknown)",
            ),
            "thickness_slack_m": Param(
                float,
                0.004,
                unit="m",
                low=0.0,
                high=0.03,
                description="a book matches thickness_m within this (plus 8 % of it)",
            ),
            "max_thickness_m": Param(
                float,
                0.066,
                unit="m",
                low=0.005,
                high=0.1,
                description="thickest book taken (the gripper's 70 mm less a little clearance)",
            ),
            "row_m": Param(
                list,
                [],
                unit="m",
                description="by: position: the catalogue's thicknesses of the books around the"
                " target, left to right (empty = none)",
            ),
            "row_index": Param(int, 0, low=0, high=200, description="the target's place in row_m"),
            "row_accept": Param(
                float,
                -2.0,
                low=-50.0,
                high=50.0,
                description="by: position with row_m: the worst row fit (log-likelihood ratio"
                " cost) taken; about -2 per book that fits",
            ),
            "row_margin": Param(
                float,
                3.0,
                low=0.0,
                high=50.0,
                description="by: position with row_m: a worse fit is taken if it beats every"
                " other book by this and the book has the catalogue's thickness",
            ),
            "row_evidence": Param(
                float,
                1.0,
                low=0.0,
                high=50.0,
                description="by: position with row_m: the neighbours (the target's own"
                " thickness left out) must fit the row by at least this",
            ),
            "row_lead": Param(
                float,
                1.0,
                low=0.0,
                high=50.0,
                description="by: position with row_m: the fit taken must beat the best fit of"
                " any other book by this",
            ),
            "follow": Param(bool, True, description="on a retry, keep the earlier target"),
            "thickness_tolerance_m": Param(
                float,
                0.004,
                unit="m",
                low=0.0,
                high=0.02,
                description="on a retry, the book must measure the first target's thickness",
            ),
        },
        reads={
            "/shelf/books": "the merged books, left to right",
            "/shelf/id": "the shelf scanned (books beyond its boards' ends are another shelf's)",
            REJECTED_KEY: "books that proved not to be the target (never taken again)",
            "/shelf/views": "the views of the scan",
            LAST_CAUSE_KEY: "why the previous attempt failed (a retry after a press may keep"
            " the earlier target)",
        },
        writes={
            "/target/book": "the target's pose-feature (bookbot_bt.skills.support.books.ShelfBook)",
            "/target/index": "its index among the books seen whole, from the left",
            "/target/first": "the target as first chosen (a retry must find the same book)",
            EXPECTED_KEY: "the catalogue's thickness of the target (m; 0 = none given)",
            ROW_KEY: "the catalogue's row around the target (m, left to right; () = none)",
            ROW_INDEX_KEY: "the target's place in that row",
            **CAUSE_WRITES,
        },
    )

    _board: tuple[ShelfBook, ...] = ()
    _rejected: tuple[ShelfBook, ...] = ()
    _row_note = ""

    def update(self) -> py_trees.common.Status:
        self._row_note = ""
        self._rejected = rejected = tuple(self.read(REJECTED_KEY, ()) or ())
        self._board = on_board(
            self.config, self.read("/shelf/id"), tuple(self.read("/shelf/books", ()) or ())
        )
        books = tuple(
            book
            for book in whole(self._board)
            if not any(same_book(book, other) for other in rejected)
        )
        if not books:
            return self._fail("no books on the blackboard (scan_shelf first)")
        previous = self.read("/target/book")
        catalogue = self.params["by"] == "position" and float(self.params["thickness_m"]) > 0.0
        self.write(EXPECTED_KEY, float(self.params["thickness_m"]) if catalogue else 0.0)
        row = self._row() if catalogue else ()
        self.write(ROW_KEY, row)
        self.write(ROW_INDEX_KEY, int(self.params["row_index"]) if row else 0)
        chosen: ShelfBook | None = None
        # with the catalogue's row, a retry finds the book again by its neighbours on the
        # fresh scan (a push moves books, it does not reorder the row)
        if bool(self.params["follow"]) and isinstance(previous, ShelfBook) and not row:
            # a retry: the book that overlaps the earlier target most (of the catalogue's
            # thickness, when it gives one)
            near = self._matching(books) if catalogue else books
            if near:
                nearest = max(near, key=lambda book: book.overlap_m(previous))
                if nearest.overlap_m(previous) > 0.0:
                    chosen = nearest
        if chosen is None:
            found = self._choose(books)
            if isinstance(found, str):
                again = self._again(books, previous) if row else None
                if again is None:
                    return self._fail(found)
                found = again
                self._row_note = "; the book the last attempt's fingers pressed on"
            chosen = found
        if chosen.thickness_m > float(self.params["max_thickness_m"]):
            return self._fail(f"the book is {chosen.thickness_m * 1e3:.0f} mm thick, too thick")
        first = self.read("/target/first")
        if isinstance(first, ShelfBook) and not catalogue:
            off_m = abs(chosen.thickness_m - first.thickness_m)
            if off_m > float(self.params["thickness_tolerance_m"]):
                return self._fail(
                    f"the book there is {chosen.thickness_m * 1e3:.1f} mm thick, the target"
                    f" was {first.thickness_m * 1e3:.1f} mm: not the same book"
                )
        elif not isinstance(first, ShelfBook):
            self.write("/target/first", chosen)
        # a book re-split at the catalogue's thickness is a part of one seen
        index = books.index(chosen) if chosen in books else _holder(books, chosen)
        self.write("/target/book", chosen)
        self.write("/target/index", index)
        self.feedback_message = f"book {index}: {chosen.describe()}{self._row_note}"
        return py_trees.common.Status.SUCCESS

    def _again(self, books: Sequence[ShelfBook], previous: object) -> ShelfBook | None:
        """On a retry after the fingers pressed on a spine or closed on nothing (causes
        "stall", "empty": the target was found, the fingers came down beside it), when the
        fresh scan does not single the target out by the row (a book pushed back a few
        millimetres is seen differently): the book of the catalogue's thickness that is
        the earlier target seen again (their spans overlap by half the narrower: a press
        pushes a book back, not a width aside; a neighbour that merely touches the old
        span is not it), if one is (a push moves books, it does not reorder the row)."""
        if not bool(self.params["follow"]) or not isinstance(previous, ShelfBook):
            return None
        if self.read(LAST_CAUSE_KEY, "") not in ("stall", "empty"):
            return None
        near = [book for book in self._matching(books) if same_book(book, previous)]
        return max(near, key=lambda book: book.overlap_m(previous)) if near else None

    def _fail(self, message: str) -> py_trees.common.Status:
        self.write(CAUSE_KEY, "lost")
        self.feedback_message = message
        return py_trees.common.Status.FAILURE

    def _choose(self, books: Sequence[ShelfBook]) -> ShelfBook | str:
        by = self.params["by"]
        if by == "index":
            index = int(self.params["book"])
            if index >= len(books):
                return f"book {index} asked, {len(books)} books seen whole"
            return books[index]
        if by == "position":
            return self._by_position(books)
        return self._by_column(books)

    def _by_position(self, books: Sequence[ShelfBook]) -> ShelfBook | str:
        """The catalogue's book: within ``tolerance_m`` of ``position_m``, of the
        catalogue's thickness when it gives one (the best match; the nearest among
        equals), else the nearest."""
        y = float(self.params["position_m"])
        window = float(self.params["tolerance_m"])
        near = [book for book in books if _distance_m(book, y) <= window]
        if not near:
            nearest = min(_distance_m(book, y) for book in books)
            return f"no book within {window * 1e3:.0f} mm of shelf y {y * 1e3:+.0f} mm" + (
                f" (nearest {nearest * 1e3:.0f} mm off)"
            )
        expected = float(self.params["thickness_m"])
        if expected <= 0.0:
            return min(near, key=lambda book: _distance_m(book, y))
        row = self._row()
        if row:
            return self._by_row(row)
        matching = self._matching(near)
        if not matching:
            seen = ", ".join(f"{book.thickness_m * 1e3:.0f}" for book in near)
            return (
                f"no book {expected * 1e3:.0f} mm thick within {window * 1e3:.0f} mm of shelf y"
                f" {y * 1e3:+.0f} mm (seen there: {seen} mm)"
            )
        # The catalogue's position is only known to within the window (no book in it is
        # likelier than another), so the thickness decides; the position breaks ties.
        return min(
            matching,
            key=lambda book: (round(abs(book.thickness_m - expected) * 2e3), _distance_m(book, y)),
        )

    def _by_row(self, row: tuple[float, ...]) -> ShelfBook | str:
        """The book in the window around which the books seen fit the catalogue's row best
        (`bookbot_bt.skills.support.row_choice`: its own thickness is one term of the fit,
        so a book the camera measured a few millimetres off is still found by its
        neighbours, but never by its own thickness alone)."""
        y = float(self.params["position_m"])
        window = float(self.params["tolerance_m"])
        rule = RowRule(
            accept=float(self.params["row_accept"]),
            clear=float(self.params["row_margin"]),
            evidence=float(self.params["row_evidence"]),
            lead=float(self.params["row_lead"]),
        )

        def allowed(book: ShelfBook) -> bool:
            return _distance_m(book, y) <= window and not any(
                same_book(book, other) for other in self._rejected
            )

        found = choose(
            self._board,
            row,
            int(self.params["row_index"]),
            float(self.params["thickness_m"]),
            allowed,
            lambda book: bool(self._matching([book])),
            rule,
            (y, window),
        )
        if isinstance(found, str):
            return found
        self._row_note = "; row fit " + found.summary()
        return found.book

    def _row(self) -> tuple[float, ...]:
        """The catalogue's row (empty when none, or when it does not hold the target)."""
        values = self.params["row_m"] or ()
        index = int(self.params["row_index"])
        if len(values) < 2 or not 0 <= index < len(values):
            return ()
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            return ()
        return tuple(float(v) for v in values)

    def _matching(self, books: Sequence[ShelfBook]) -> list[ShelfBook]:
        """The books within the window of the catalogue's position and thickness."""
        y = float(self.params["position_m"])
        window = float(self.params["tolerance_m"])
        expected = float(self.params["thickness_m"])
        slack = float(self.params["thickness_slack_m"]) + 0.08 * expected
        return [
            book
            for book in books
            if _distance_m(book, y) <= window and abs(book.thickness_m - expected) <= slack
        ]

    def _by_column(self, books: Sequence[ShelfBook]) -> ShelfBook | str:
        views = tuple(self.read("/shelf/views", ()) or ())
        if not views:
            return "no views on the blackboard (scan_shelf first)"
        which = int(self.params["view"])
        if which >= len(views):
            return f"view {which} asked, the scan took {len(views)}"
        view = views[len(views) // 2] if which < 0 else views[which]
        column = float(self.params["column_px"])
        matrix = sensor_model(self.config).camera_matrix
        fx, cx = float(matrix[0, 0]), float(matrix[0, 2])
        best: ShelfBook | None = None
        best_px = math.inf
        for book in books:
            left, right = _columns(book, view, fx, cx)
            off = 0.0 if left <= column <= right else min(abs(column - left), abs(column - right))
            if off < best_px:
                best, best_px = book, off
        if best is None or best_px > 3.0:
            return f"no book under column {column:.0f}"
        return best


def on_board(config: object, shelf: object, books: Sequence[object]) -> tuple[ShelfBook, ...]:
    """The books seen that stand on the scanned board: a view near a board's end also
    sees the next shelf across the gap between them, whose books are no neighbours."""
    seen = tuple(b for b in books if isinstance(b, ShelfBook))
    if not isinstance(shelf, str) or not shelf:
        return seen
    try:
        half = 0.5 * float(library_map(config).shelf(shelf).length_m)
    except BookbotError:
        return seen
    return tuple(b for b in seen if abs(b.y_center_m) <= half + END_SLACK_M)


def _holder(books: Sequence[ShelfBook], part: ShelfBook) -> int:
    """Index of the book seen that holds most of ``part``."""
    return max(range(len(books)), key=lambda i: books[i].overlap_m(part))


def _distance_m(book: ShelfBook, y_m: float) -> float:
    if book.y_right_m <= y_m <= book.y_left_m:
        return 0.0
    return min(abs(y_m - book.y_left_m), abs(y_m - book.y_right_m))


def _columns(book: ShelfBook, view: View, fx: float, cx: float) -> tuple[float, float]:
    """Rectified image columns of a book's edges in a view (left < right)."""
    import numpy as np

    T = np.linalg.inv(view.T_shelf_camera)
    cols = []
    for y in (book.y_left_m, book.y_right_m):
        p = T @ np.array([book.spine_x_m, y, 0.0, 1.0])
        cols.append(cx - fx * float(p[1]) / float(p[0]))
    return min(cols), max(cols)
