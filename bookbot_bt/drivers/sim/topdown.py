"""A top-down picture of the library: shelves, route graph, books on the floor, the robot.

Drawn with OpenCV into a BGR image, x to the right and y up, ``px_per_m`` pixels a metre.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import cv2
import numpy as np
import numpy.typing as npt

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim.base import BASE_HALF_M

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

Image = npt.NDArray[np.uint8]

SHELF = (90, 120, 160)
ROUTE = (200, 200, 200)
PATH = (200, 90, 30)
ROBOT = (40, 40, 200)
FLOOR_BOOK = (0, 0, 255)
TEXT = (30, 30, 30)


class Canvas:
    """World metres to image pixels."""

    def __init__(
        self, low: tuple[float, float], high: tuple[float, float], px_per_m: float
    ) -> None:
        self.low = low
        self.px_per_m = px_per_m
        self.width = math.ceil((high[0] - low[0]) * px_per_m)
        self.height = math.ceil((high[1] - low[1]) * px_per_m)
        self.image: Image = np.full((self.height, self.width, 3), 255, np.uint8)

    def px(self, x_m: float, y_m: float) -> tuple[int, int]:
        return (
            round((x_m - self.low[0]) * self.px_per_m),
            round(self.height - 1 - (y_m - self.low[1]) * self.px_per_m),
        )

    def polygon(
        self, points: Sequence[tuple[float, float]], colour: tuple[int, int, int], filled: bool
    ) -> None:
        pts = np.array([self.px(x, y) for x, y in points], np.int32).reshape(-1, 1, 2)
        if filled:
            cv2.fillPoly(self.image, [pts], colour, cv2.LINE_AA)
        else:
            cv2.polylines(self.image, [pts], True, colour, 2, cv2.LINE_AA)

    def line(
        self, points: Sequence[tuple[float, float]], colour: tuple[int, int, int], width: int
    ) -> None:
        if len(points) < 2:
            return
        pts = np.array([self.px(x, y) for x, y in points], np.int32).reshape(-1, 1, 2)
        cv2.polylines(self.image, [pts], False, colour, width, cv2.LINE_AA)

    def text(self, x_m: float, y_m: float, text: str, colour: tuple[int, int, int] = TEXT) -> None:
        cv2.putText(
            self.image,
            text,
            self.px(x_m, y_m),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.45,
            colour,
            1,
            cv2.LINE_AA,
        )


def _rectangle(pose: Pose2D, half_x: float, half_y: float) -> list[tuple[float, float]]:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    corners = ((half_x, half_y), (-half_x, half_y), (-half_x, -half_y), (half_x, -half_y))
    return [(pose.x + c * x - s * y, pose.y + s * x + c * y) for x, y in corners]


def draw_library(world: SimWorld, *, px_per_m: float = 120.0, margin_m: float = 0.6) -> Image:
    """The library from above with the robot where it truly is and the path it drove."""
    library = world.library
    xs: list[float] = []
    ys: list[float] = []
    for shelf in library.shelves.values():
        for x, y in shelf.footprint():
            xs.append(x)
            ys.append(y)
    for x, y in library.graph.nodes.values():
        xs.append(x)
        ys.append(y)
    canvas = Canvas(
        (min(xs) - margin_m, min(ys) - margin_m), (max(xs) + margin_m, max(ys) + margin_m), px_per_m
    )
    for a, b in library.graph.edges:
        canvas.line([library.graph.node(a), library.graph.node(b)], ROUTE, 3)
    for name, (x, y) in library.graph.nodes.items():
        cv2.circle(canvas.image, canvas.px(x, y), 4, ROUTE, -1, cv2.LINE_AA)
        canvas.text(x + 0.05, y - 0.12, name, (150, 150, 150))
    for shelf in library.shelves.values():
        canvas.polygon(list(shelf.footprint()), SHELF, filled=True)
        cx, cy = shelf.to_world(shelf.depth_m / 2, 0.0)
        canvas.text(cx - 0.1, cy - 0.05, shelf.id, (255, 255, 255))
    home = library.home
    cv2.drawMarker(canvas.image, canvas.px(home.x, home.y), TEXT, cv2.MARKER_STAR, 14, 2)
    canvas.text(home.x + 0.08, home.y + 0.08, "home")
    for book in world.truth().on_floor:
        T = book.T_world_book
        centre = T @ np.array([book.depth_m / 2, 0.0, book.height_m / 2, 1.0])
        yaw = math.atan2(float(T[1, 0]), float(T[0, 0]))
        pose = Pose2D(float(centre[0]), float(centre[1]), yaw)
        canvas.polygon(
            _rectangle(pose, book.depth_m / 2, book.height_m / 2), FLOOR_BOOK, filled=True
        )
    canvas.line([*world.base.path, (world.base.true_pose.x, world.base.true_pose.y)], PATH, 2)
    pose = world.base.true_pose
    canvas.polygon(_rectangle(pose, BASE_HALF_M, BASE_HALF_M), ROBOT, filled=False)
    tip = (pose.x + BASE_HALF_M * math.cos(pose.yaw), pose.y + BASE_HALF_M * math.sin(pose.yaw))
    canvas.line([(pose.x, pose.y), tip], ROBOT, 2)
    hand = world.hand()["gripper"][:3, 3]
    cv2.circle(canvas.image, canvas.px(float(hand[0]), float(hand[1])), 5, ROBOT, -1, cv2.LINE_AA)
    return canvas.image
