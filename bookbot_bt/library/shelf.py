"""A shelf of the library: its floor pose, its boards and the shelf frame S of each board.

Frames follow docs/frames.md: the shelf frame S of a board has its origin at the middle of
the board's front edge, on the board's top surface, x into the shelf, y to the left as seen
from the aisle, z up. A shelf's floor pose is the (x, y, yaw) of S's origin and x axis on
the floor plan; its boards differ only by their height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.library.books import BookSpec
from bookbot_bt.library.errors import LibraryError

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Board:
    """One board of a shelf.

    Attributes:
        index: 0 for the lowest board, counting up.
        height_m: height of the board's top surface above the floor.
        clearance_m: free height above the board (to the next board or the shelf's top).
        books: books listed in the map for this board, left to right; empty when the
            simulation generates them from its seed.
    """

    index: int
    height_m: float
    clearance_m: float
    books: tuple[BookSpec, ...] = ()


@dataclass(frozen=True)
class Shelf:
    """A bookshelf on the floor plan.

    Attributes:
        id: the shelf's name in the map ("A1").
        pose: floor pose of the shelf frame's origin and x axis (into the shelf).
        length_m: usable length along the shelf's y axis (books span y in +-length/2).
        depth_m: depth of the boards along x, from the front edge to the back wall.
        boards: the boards, lowest first.
        node: the route-graph node nearest to the shelf, if the map names one.
    """

    id: str
    pose: Pose2D
    length_m: float
    depth_m: float
    boards: tuple[Board, ...]
    node: str = ""
    _transforms: dict[int, FloatArray] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def board(self, index: int) -> Board:
        """The board ``index`` (0 = lowest); LibraryError when there is none."""
        if not 0 <= index < len(self.boards):
            raise LibraryError(f"shelf {self.id} has boards 0..{len(self.boards) - 1}, not {index}")
        return self.boards[index]

    def board_at_height(self, z_m: float) -> Board:
        """The highest board whose top surface lies at or below ``z_m`` (the lowest if none)."""
        below = [board for board in self.boards if board.height_m <= z_m]
        return below[-1] if below else self.boards[0]

    def T_world_shelf(self, board: int) -> FloatArray:
        """Pose (4 x 4, read-only) of board ``board``'s shelf frame S in the world frame."""
        cached = self._transforms.get(board)
        if cached is not None:
            return cached
        height = self.board(board).height_m
        c, s = math.cos(self.pose.yaw), math.sin(self.pose.yaw)
        T = np.array(
            [
                [c, -s, 0.0, self.pose.x],
                [s, c, 0.0, self.pose.y],
                [0.0, 0.0, 1.0, height],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        T.setflags(write=False)
        self._transforms[board] = T
        return T

    def to_world(self, x_m: float, y_m: float) -> tuple[float, float]:
        """A point given in the shelf's floor coordinates (x in, y left) on the floor plan."""
        c, s = math.cos(self.pose.yaw), math.sin(self.pose.yaw)
        return (self.pose.x + c * x_m - s * y_m, self.pose.y + s * x_m + c * y_m)

    def to_shelf(self, x_m: float, y_m: float) -> tuple[float, float]:
        """A floor-plan point in the shelf's floor coordinates (x into the shelf, y left)."""
        c, s = math.cos(self.pose.yaw), math.sin(self.pose.yaw)
        dx, dy = x_m - self.pose.x, y_m - self.pose.y
        return (c * dx + s * dy, -s * dx + c * dy)

    def footprint(self) -> tuple[tuple[float, float], ...]:
        """The shelf's four floor corners in the world frame (counter-clockwise)."""
        half = self.length_m / 2.0
        corners = ((0.0, -half), (self.depth_m, -half), (self.depth_m, half), (0.0, half))
        return tuple(self.to_world(x, y) for x, y in corners)

    def contains(self, x_m: float, y_m: float, margin_m: float = 0.0) -> bool:
        """Whether a floor-plan point lies on the shelf's footprint grown by ``margin_m``."""
        sx, sy = self.to_shelf(x_m, y_m)
        half = self.length_m / 2.0 + margin_m
        return -margin_m <= sx <= self.depth_m + margin_m and -half <= sy <= half
