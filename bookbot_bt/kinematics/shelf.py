"""The shelf as the planner sees it: boxes for the board, the back and the books.

Frames follow docs/frames.md: the shelf frame S sits at the middle of a board's front
edge on its top surface, x into the shelf, y to the left, z up. `ShelfModel.board` builds
the board (and, if wanted, the back and the board above); `book_box` turns a book
pose-feature (SENSOR.md) into a box standing on the board; `shelf_frame` builds S from
the library map's plain numbers.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.robot import FloatArray, frozen


def shelf_frame(x_m: float, y_m: float, yaw_rad: float, board_z_m: float) -> Any:
    """The shelf frame S (pin.SE3) from a floor pose of its x axis and a board height."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return pin.SE3(rotation, np.array([x_m, y_m, board_z_m], dtype=np.float64))


@dataclass(frozen=True)
class Box:
    """A named obstacle: a box of ``size_m`` (x, y, z) centred on ``T_world_box``."""

    name: str
    size_m: FloatArray
    T_world_box: Any

    def __post_init__(self) -> None:
        size = frozen(self.size_m)
        if size.shape != (3,) or np.any(size <= 0):
            raise ValueError(f"box {self.name!r}: size must be three positive lengths")
        object.__setattr__(self, "size_m", size)
        object.__setattr__(self, "T_world_box", pin.SE3(self.T_world_box))


@dataclass(frozen=True)
class ShelfModel:
    """The shelf frame and the obstacles around a book (boxes in the world frame)."""

    T_world_shelf: Any
    boxes: tuple[Box, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "T_world_shelf", pin.SE3(self.T_world_shelf))
        names = [box.name for box in self.boxes]
        if len(set(names)) != len(names):
            raise ValueError(f"obstacle names must be unique: {names}")

    @classmethod
    def board(
        cls,
        T_world_shelf: Any,
        *,
        length_m: float = 1.0,
        depth_m: float = 0.3,
        thickness_m: float = 0.02,
        back: bool = True,
        clearance_m: float | None = None,
    ) -> ShelfModel:
        """A board (top surface at S's z = 0) with the back and, optionally, the board above.

        Args:
            T_world_shelf: the shelf frame S in the world.
            length_m: along S's y; depth_m: along x; thickness_m of the boards and back.
            back: add the back panel behind the books.
            clearance_m: height of the board above (its underside), None for none.
        """
        T = pin.SE3(T_world_shelf)
        height = clearance_m if clearance_m is not None else 0.35

        def at(x: float, y: float, z: float) -> Any:
            return T * pin.SE3(np.eye(3), np.array([x, y, z]))

        boxes = [
            Box(
                "board",
                np.array([depth_m, length_m, thickness_m]),
                at(depth_m / 2, 0, -thickness_m / 2),
            )
        ]
        if back:
            size = np.array([thickness_m, length_m, height])
            boxes.append(Box("back", size, at(depth_m + thickness_m / 2, 0, height / 2)))
        if clearance_m is not None:
            size = np.array([depth_m, length_m, thickness_m])
            boxes.append(
                Box("board_above", size, at(depth_m / 2, 0, clearance_m + thickness_m / 2))
            )
        return cls(T, tuple(boxes))

    def with_boxes(self, boxes: Iterable[Box]) -> ShelfModel:
        """A copy with more obstacles."""
        return replace(self, boxes=(*self.boxes, *boxes))

    def without(self, *names: str) -> ShelfModel:
        """A copy without the named obstacles."""
        return replace(self, boxes=tuple(box for box in self.boxes if box.name not in names))

    def box(self, name: str) -> Box:
        for box in self.boxes:
            if box.name == name:
                return box
        raise KeyError(f"no obstacle {name!r}; obstacles: {', '.join(b.name for b in self.boxes)}")

    def shelf_point(self, p_world: Sequence[float]) -> FloatArray:
        """A world point in shelf coordinates."""
        return frozen(self.T_world_shelf.actInv(np.asarray(p_world, dtype=np.float64)))
