"""Ground truth of the simulated world, for tests and benchmarks (never for skills)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, frozen, lean_of


@dataclass(frozen=True)
class BookTruth:
    """Where one book really is.

    Attributes:
        id: stable id ``SHELF-BOARD-INDEX``; ``shelf``, ``board``, ``index`` where it began.
        place: "shelf", "gripper" or "floor".
        T_shelf_book: pose in its board's shelf frame (read-only; meaningless on the floor).
        T_world_book: pose in the world (read-only).
        thickness_m, height_m, depth_m, mass_kg: its size.
        lean: its lean now (rad, SENSOR.md sign).
        displacement_m: how far its origin moved from where it was generated.
    """

    id: str
    shelf: str
    board: int
    index: int
    place: str
    T_shelf_book: FloatArray
    T_world_book: FloatArray
    thickness_m: float
    height_m: float
    depth_m: float
    mass_kg: float
    lean: float
    displacement_m: float

    @property
    def y_left_m(self) -> float:
        """y of its bottom left (+y) spine corner, shelf frame."""
        corner = self.T_shelf_book @ np.array([0.0, self.thickness_m / 2, 0.0, 1.0])
        return float(corner[1])


def book_truth(book: SimBook, initial: FloatArray) -> BookTruth:
    """The truth of one book now; ``initial`` is its generated pose."""
    moved = float(np.linalg.norm(book.T_shelf_book[:3, 3] - initial[:3, 3]))
    return BookTruth(
        id=book.id,
        shelf=book.shelf,
        board=book.board,
        index=book.index,
        place=book.place.value,
        T_shelf_book=frozen(book.T_shelf_book),
        T_world_book=frozen(book.T_world_book),
        thickness_m=book.thickness_m,
        height_m=book.height_m,
        depth_m=book.depth_m,
        mass_kg=book.mass_kg,
        lean=lean_of(book.T_shelf_book),
        displacement_m=moved,
    )


@dataclass(frozen=True)
class WorldTruth:
    """The whole world at one time.

    Attributes:
        time_s: the world's clock time.
        base_pose: the base's true pose; ``base_belief`` what its odometry says.
        books: every book by id.
        in_gripper: the books between the fingers (empty when none).
        holding: what the gripper reports.
        grasp_clean: whether the present grasp holds off the board (None: no grasp).
        on_floor: the books lying on the floor.
        gripper_width_m: the fingers' opening.
        arm_q: the arm's joint angles (read-only).
        T_world_camera: the camera's true pose, wavering included (read-only).
        events: what the world logged ("finger pushes ...", "grasp ...", "... fell").
    """

    time_s: float
    base_pose: Pose2D
    base_belief: Pose2D
    books: Mapping[str, BookTruth]
    in_gripper: tuple[BookTruth, ...]
    holding: bool
    grasp_clean: bool | None
    on_floor: tuple[BookTruth, ...]
    gripper_width_m: float
    arm_q: FloatArray
    T_world_camera: FloatArray
    events: tuple[str, ...]

    def book(self, book_id: str) -> BookTruth:
        return self.books[book_id]

    def shelf_books(self, shelf: str, board: int) -> list[BookTruth]:
        """The books of a board still on it, left to right (+y to -y)."""
        books = [
            b
            for b in self.books.values()
            if b.shelf == shelf and b.board == board and b.place == "shelf"
        ]
        return sorted(books, key=lambda b: -float(b.T_shelf_book[1, 3]))
