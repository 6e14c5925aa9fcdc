"""Reading the library map YAML (docs/simulation.md gives the format) with checked keys.

Every error is a ConfigError naming the file and the key (``shelves[1].boards_m[0]``).
Lengths in the file are in metres (``_m``) except the books', in millimetres (``_mm``),
and angles in degrees (``_deg``); inside the code everything is metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.errors import ConfigError
from bookbot_bt.library.books import BookSpec
from bookbot_bt.library.graph import RouteGraph
from bookbot_bt.library.shelf import Board, Shelf

TOP_KEYS = ("name", "home", "poses", "stand_distance_m", "board_thickness_m", "shelves", "route")
SHELF_KEYS = ("id", "pose", "length_m", "depth_m", "height_m", "boards_m", "node", "books")
POSE_KEYS = ("x_m", "y_m", "yaw_deg")
BOOK_KEYS = (
    "thickness_mm",
    "height_mm",
    "depth_mm",
    "mass_g",
    "gap_mm",
    "lean_deg",
    "spine_x_mm",
    "title",
)


class Reader:
    """Typed access to a YAML mapping that names the file and key in every error."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, message: str) -> ConfigError:
        return ConfigError(message, source=self.source, key=key)

    def mapping(self, value: Any, key: str, allowed: tuple[str, ...]) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(key, "expected a mapping")
        unknown = sorted(str(k) for k in value if k not in allowed)
        if unknown:
            where = f"{key}.{unknown[0]}" if key else unknown[0]
            raise self.fail(where, f"unknown key (expected one of {', '.join(allowed)})")
        return value

    def number(
        self, value: Any, key: str, *, low: float | None = None, high: float | None = None
    ) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(key, f"expected a number, got {value!r}")
        number = float(value)
        if not math.isfinite(number):
            raise self.fail(key, "expected a finite number")
        if low is not None and number < low:
            raise self.fail(key, f"must be at least {low:g}, got {number:g}")
        if high is not None and number > high:
            raise self.fail(key, f"must be at most {high:g}, got {number:g}")
        return number

    def text(self, value: Any, key: str) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail(key, "expected a non-empty string")
        return value

    def pose(self, value: Any, key: str) -> Pose2D:
        data = self.mapping(value, key, POSE_KEYS)
        for name in POSE_KEYS:
            if name not in data:
                raise self.fail(f"{key}.{name}", "missing")
        return Pose2D(
            self.number(data["x_m"], f"{key}.x_m"),
            self.number(data["y_m"], f"{key}.y_m"),
            math.radians(self.number(data["yaw_deg"], f"{key}.yaw_deg")),
        )


def parse_books(reader: Reader, value: Any, key: str) -> tuple[BookSpec, ...]:
    """A board's listed books, left to right."""
    if not isinstance(value, list):
        raise reader.fail(key, "expected a list of books")
    books = []
    for i, raw in enumerate(value):
        where = f"{key}[{i}]"
        data = reader.mapping(raw, where, BOOK_KEYS)
        for name in ("thickness_mm", "height_mm", "depth_mm"):
            if name not in data:
                raise reader.fail(f"{where}.{name}", "missing")

        def mm(
            name: str, default: float, data: Mapping[str, Any] = data, where: str = where
        ) -> float:
            return reader.number(data.get(name, default), f"{where}.{name}") / 1000.0

        book = BookSpec(
            thickness_m=mm("thickness_mm", 0.0),
            height_m=mm("height_mm", 0.0),
            depth_m=mm("depth_mm", 0.0),
            mass_kg=reader.number(data.get("mass_g", 250.0), f"{where}.mass_g") / 1000.0,
            gap_m=mm("gap_mm", 0.0),
            lean=math.radians(reader.number(data.get("lean_deg", 0.0), f"{where}.lean_deg")),
            spine_x_m=mm("spine_x_mm", 0.0),
            title=str(data.get("title", "")),
        )
        problems = book.problems()
        if problems:
            raise reader.fail(where, problems[0])
        books.append(book)
    return tuple(books)


def parse_shelf(reader: Reader, value: Any, key: str, board_thickness_m: float) -> Shelf:
    """One entry of ``shelves``."""
    data = reader.mapping(value, key, SHELF_KEYS)
    for name in ("id", "pose", "length_m", "depth_m", "boards_m"):
        if name not in data:
            raise reader.fail(f"{key}.{name}", "missing")
    shelf_id = reader.text(data["id"], f"{key}.id")
    length = reader.number(data["length_m"], f"{key}.length_m", low=0.2, high=5.0)
    depth = reader.number(data["depth_m"], f"{key}.depth_m", low=0.15, high=1.0)
    raw_boards = data["boards_m"]
    if not isinstance(raw_boards, list) or not raw_boards:
        raise reader.fail(f"{key}.boards_m", "expected a non-empty list of heights")
    heights = [
        reader.number(h, f"{key}.boards_m[{i}]", low=0.0, high=3.0)
        for i, h in enumerate(raw_boards)
    ]
    for i in range(1, len(heights)):
        if heights[i] <= heights[i - 1] + board_thickness_m:
            raise reader.fail(f"{key}.boards_m[{i}]", "board heights must increase")
    top = reader.number(data.get("height_m", heights[-1] + 0.4), f"{key}.height_m", low=heights[-1])
    listed: dict[int, tuple[BookSpec, ...]] = {}
    raw_books = data.get("books", {}) or {}
    if not isinstance(raw_books, Mapping):
        raise reader.fail(f"{key}.books", "expected a mapping of board index to a list of books")
    for board_key, books in raw_books.items():
        if isinstance(board_key, bool) or not isinstance(board_key, int):
            raise reader.fail(f"{key}.books.{board_key}", "expected a board index")
        if not 0 <= board_key < len(heights):
            raise reader.fail(f"{key}.books.{board_key}", f"no board {board_key}")
        listed[board_key] = parse_books(reader, books, f"{key}.books.{board_key}")
    boards = []
    for i, height in enumerate(heights):
        ceiling = heights[i + 1] - board_thickness_m if i + 1 < len(heights) else top
        boards.append(Board(i, height, ceiling - height, listed.get(i, ())))
        total = sum(b.thickness_m + b.gap_m for b in listed.get(i, ()))
        if total > length:
            raise reader.fail(f"{key}.books.{i}", f"the books need {total:.3f} m of {length} m")
    node = data.get("node", "")
    return Shelf(
        shelf_id,
        reader.pose(data["pose"], f"{key}.pose"),
        length,
        depth,
        tuple(boards),
        str(node) if node else "",
    )


def parse_route(reader: Reader, value: Any) -> RouteGraph:
    """The ``route`` section: ``nodes: {name: [x_m, y_m]}`` and ``edges: [[a, b], ...]``."""
    data = reader.mapping(value, "route", ("nodes", "edges"))
    raw_nodes = data.get("nodes")
    if not isinstance(raw_nodes, Mapping) or not raw_nodes:
        raise reader.fail("route.nodes", "expected a mapping of node name to [x_m, y_m]")
    nodes: dict[str, tuple[float, float]] = {}
    for name, point in raw_nodes.items():
        key = f"route.nodes.{name}"
        if not isinstance(point, list) or len(point) != 2:
            raise reader.fail(key, "expected [x_m, y_m]")
        nodes[str(name)] = (reader.number(point[0], key), reader.number(point[1], key))
    raw_edges = data.get("edges")
    if not isinstance(raw_edges, list) or not raw_edges:
        raise reader.fail("route.edges", "expected a list of [node, node] pairs")
    edges = []
    for i, edge in enumerate(raw_edges):
        key = f"route.edges[{i}]"
        if not isinstance(edge, list) or len(edge) != 2:
            raise reader.fail(key, "expected [node, node]")
        for end in edge:
            if str(end) not in nodes:
                raise reader.fail(key, f"unknown node {end!r}")
        if edge[0] == edge[1]:
            raise reader.fail(key, "an edge must join two different nodes")
        edges.append((str(edge[0]), str(edge[1])))
    graph = RouteGraph(nodes, edges)
    parts = graph.components()
    if len(parts) > 1:
        smallest = sorted(parts, key=len)[0]
        lonely = sorted(smallest)[0]
        raise reader.fail(f"route.nodes.{lonely}", "not connected to the rest of the route graph")
    return graph
