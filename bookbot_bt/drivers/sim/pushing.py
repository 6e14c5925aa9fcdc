"""Books giving way to the finger plates, step by step (the rules of `.contact`).

`Pushing.resolve` is called by the world for every step of the arm: it finds the plate
samples inside the books of the board the fingertips are at, applies the rule that clears
each (wedge aside with a chain, tip, push back), and returns the reason when the motion
must stall instead (a board, the back wall, a book that cannot give way).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.contact import Push, choose_push, inside, overlap_y, tilted
from bookbot_bt.drivers.sim.geometry import FloatArray, lean_of
from bookbot_bt.drivers.sim.hand import HandPoses
from bookbot_bt.drivers.sim.reaction import Reaction, back_press_n, push_force_shelf
from bookbot_bt.library import Shelf

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: Gravity, m/s^2.
GRAVITY = 9.81
#: How many times the books may give way to the plates within one step.
MAX_PUSH_ROUNDS = 4
#: A book of a pushed chain leaning toward its pusher by more than this turns back, rad.
TIP_BACK_MIN_RAD = math.radians(1.0)
#: Rounds of turning it back until it clears the pusher.
TIP_BACK_ROUNDS = 6


class Pushing:
    """The fingers' effect on the books of the board they are at."""

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        #: the forces the books pressed on the plates with in the last step resolved
        self.reactions: list[Reaction] = []
        self._chain_n = 0.0

    def resolve(self, hand: HandPoses) -> str:
        """Let books give way to the plates at ``hand``; a reason when something cannot.
        The forces it took are left in ``reactions`` (`bookbot_bt.drivers.sim.reaction`)."""
        self.reactions = []
        where = self.world.workplace(self.world.tips(hand))
        if where is None:
            return ""
        shelf, board = where
        T_world_shelf = shelf.T_world_shelf(board)
        left, right = self.world.plates(hand, T_world_shelf)
        here = shelf.board(board).height_m
        slab = self.world.library.board_thickness_m
        for plate in (left, right):
            p = plate.points
            in_shelf = (p[:, 0] > 0.0) & (np.abs(p[:, 1]) < shelf.length_m / 2)
            for other in shelf.boards:
                top = other.height_m - here
                if np.any(in_shelf & (p[:, 2] < top) & (p[:, 2] > top - slab)):
                    return f"{plate.name} stalled on board {other.index} of {shelf.id}"
            if np.any(in_shelf & (p[:, 0] > shelf.depth_m)):
                return f"{plate.name} stalled on the back wall of {shelf.id}"
        every = np.concatenate([left.points, right.points])
        low, high = every.min(axis=0), every.max(axis=0)
        books = [
            b
            for b in self.world.boards[(shelf.id, board)]
            if b.place is Place.SHELF and _near(b, low, high)
        ]
        if not books:
            return ""
        pressed: dict[tuple[str, str], Reaction] = {}
        R_world_shelf = T_world_shelf[:3, :3]
        for _ in range(MAX_PUSH_ROUNDS):
            moved = False
            for plate in (left, right):
                for book in books:
                    local = inside(book, plate.points)
                    if not len(local):
                        continue
                    push = choose_push(
                        book,
                        local,
                        wedge_m=self.world.settings.wedge_m,
                        tilt_m=self.world.settings.tilt_m,
                        shelf_depth_m=shelf.depth_m,
                    )
                    point = book.T_shelf_book @ np.append(local.mean(axis=0), 1.0)
                    self._chain_n = 0.0
                    reason = self._apply(push, book, shelf, board)
                    if reason:
                        return f"{plate.name}: {reason}"
                    force = push_force_shelf(
                        push.kind,
                        push.amount,
                        book,
                        board_friction=self.world.settings.board_friction,
                        friction=self.world.settings.friction,
                        chain_n=self._chain_n,
                    )
                    pressed[(plate.name, book.id)] = Reaction(
                        plate.name, (T_world_shelf @ point)[:3], R_world_shelf @ force
                    )
                    self.reactions = list(pressed.values())
                    moved = True
            if not moved:
                return ""
        return f"fingers wedged between the books of {shelf.id}/{board}"

    def _apply(self, push: Push, book: SimBook, shelf: Shelf, board: int) -> str:
        if push.kind == "stall":
            return str(push.reason)
        if push.kind == "back":
            settings = self.world.settings
            press_n = back_press_n(book, settings.friction, settings.board_friction)
            if press_n > settings.push_force_n:
                return (
                    f"stalled on book {book.id} (on its top: dragging it back takes pressing"
                    f" {press_n:.1f} N, more than {settings.push_force_n:.1f} N)"
                )
        before = book.T_shelf_book
        if push.kind == "aside":
            reason = self._slide(book, push.amount, shelf)
            if reason:
                return reason
        elif push.kind == "tilt":
            T = tilted(book, push.amount)
            if abs(lean_of(T)) > max(math.radians(30.0), abs(lean_of(before)) + 1e-9):
                return f"stalled on book {book.id} (it cannot tip further)"
            self.world.set_pose(book, T, shelf, board)
            book.tipped_s = self.world.now_s
        else:
            T = np.array(book.T_shelf_book)
            T[0, 3] += push.amount
            self.world.set_pose(book, T, shelf, board)
        book.moved_m += float(np.linalg.norm(book.T_shelf_book[:3, 3] - before[:3, 3]))
        if push.kind == "tilt":
            note = f"tilt {book.id} by {math.degrees(push.amount):.1f} deg"
        else:
            note = f"{push.kind} {book.id} by {push.amount * 1e3:.1f} mm"
        if not book.history or book.history[-1].split(" by ")[0] != note.split(" by ")[0]:
            self.world.log(self.world.now_s, f"finger pushes: {note}")
        book.history.append(note)
        return ""

    def _slide(self, book: SimBook, dy: float, shelf: Shelf) -> str:
        """Slide ``book`` sideways by ``dy`` and push the books it meets along (a chain).

        A book of the chain that leans toward the book pushing it is turned back toward
        upright first (about the corner it rests on): lifting its centre of mass that way
        takes about ``m g (h/2 sin - t/2 cos) / h``, a fraction of a newton, against the
        board's friction under it to slide it, a newton or more; as MuJoCo's rows do. Nothing
        moves when the chain would press a book into a side panel, or when the board's
        friction under the books that slide is more than the finger can push
        (``push_force_n``): the finger stalls instead.
        """
        direction = 1.0 if dy > 0 else -1.0
        row = [b for b in self.world.boards[(shelf.id, book.board)] if b.place is Place.SHELF]
        order = sorted(row, key=lambda b: -float(b.T_shelf_book[1, 3]))
        i = order.index(book)
        chain = order[i::-1] if direction > 0 else order[i:]
        before = {b.id: b.T_shelf_book for b in chain}
        moved = [book]
        T = np.array(book.T_shelf_book)
        T[1, 3] += dy
        book.T_shelf_book = T  # tentative: set for real (or undone) below
        pusher = book
        sliding = [book]
        for other in chain[1:]:
            need = overlap_y(pusher, other, direction)
            if need <= 0.0:
                break
            moved.append(other)
            if _tip_back(pusher, other, direction):
                need = overlap_y(pusher, other, direction)
            if need > 0.0:
                T = np.array(other.T_shelf_book)
                T[1, 3] += direction * need
                other.T_shelf_book = T
                sliding.append(other)
            pusher = other
        edge = pusher.section()[:, 0]
        settings = self.world.settings
        load_n = sum(settings.board_friction * b.mass_kg * GRAVITY for b in sliding)
        self._chain_n = load_n
        reason = ""
        if edge.max() > shelf.length_m / 2 + 1e-6 or edge.min() < -shelf.length_m / 2 - 1e-6:
            reason = f"stalled on book {book.id} (the row is pressed against the side panel)"
        elif load_n > settings.push_force_n:
            reason = (
                f"stalled on book {book.id} ({len(moved)} books, {load_n:.1f} N of friction"
                f" against at most {settings.push_force_n:.1f} N)"
            )
        for b in moved:
            T, b.T_shelf_book = b.T_shelf_book, before[b.id]
            if not reason:
                self.world.set_pose(b, T, shelf, b.board)
        return reason


def _tip_back(pusher: SimBook, other: SimBook, direction: float) -> bool:
    """Turn ``other``, if it leans toward ``pusher``, back toward upright until it clears
    it (tentatively, as `Pushing._slide` moves the chain); whether it turned."""
    lean = lean_of(other.T_shelf_book)
    if lean * direction > -TIP_BACK_MIN_RAD:
        return False
    for _ in range(TIP_BACK_ROUNDS):
        need = overlap_y(pusher, other, direction)
        lean = lean_of(other.T_shelf_book)
        if need <= 0.0 or abs(lean) < 1e-9:
            break
        top = float(pusher.section()[:, 1].max())
        lever = max(0.05, min(top, other.height_m * math.cos(lean)))
        angle = min(abs(lean), need / lever + 1e-4)
        other.T_shelf_book = tilted(other, direction * angle)
    return True


def _near(book: SimBook, low: FloatArray, high: FloatArray, margin_m: float = 0.01) -> bool:
    """Whether a book's bounding box comes within ``margin_m`` of the box [low, high]."""
    book_low, book_high = book.bounds()
    return bool(np.all(book_low <= high + margin_m) and np.all(book_high >= low - margin_m))
