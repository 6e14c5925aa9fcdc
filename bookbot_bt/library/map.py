"""The library map: shelves, named poses and the route graph, loaded from YAML.

```python
from bookbot_bt.library import LibraryMap
lib = LibraryMap.load()                       # the shipped default library
shelf = lib.shelf("A1")                       # floor pose, boards, length, depth
stand = lib.stand_pose("A1")                  # where the base stands to scan it
path = lib.route(start_pose, "A1")            # list[Pose2D] along the route graph
T = lib.T_world_shelf("A1", board=1)          # 4 x 4 pose of that board's shelf frame
```
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.errors import ConfigError
from bookbot_bt.library.errors import LibraryError
from bookbot_bt.library.graph import RouteGraph
from bookbot_bt.library.parse import TOP_KEYS, Reader, parse_route, parse_shelf
from bookbot_bt.library.shelf import FloatArray, Shelf

DEFAULT_PATH = Path(__file__).resolve().parent.parent / "data" / "library.yaml"

#: Default distance from a shelf's front edge to the base's centre when scanning it.
STAND_DISTANCE_M = 0.55

#: Base footprint half-width used to check that stand poses and routes miss the shelves.
BASE_HALF_WIDTH_M = 0.25


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


@dataclass(frozen=True)
class LibraryMap:
    """A validated library map (immutable).

    Attributes:
        name: the map's name.
        shelves: by id, in file order.
        poses: named floor poses; always holds "home" (the desk where books are brought).
        graph: the aisles' route graph.
        stand_distance_m: base centre to shelf front edge when scanning.
        board_thickness_m: thickness of every board.
        source: the file it came from.
    """

    name: str
    shelves: Mapping[str, Shelf]
    poses: Mapping[str, Pose2D]
    graph: RouteGraph
    stand_distance_m: float = STAND_DISTANCE_M
    board_thickness_m: float = 0.02
    source: str = "<memory>"

    @classmethod
    def load(cls, path: str | Path | None = None) -> LibraryMap:
        """Read and check a map file; None reads the shipped default library."""
        file = Path(path) if path is not None else DEFAULT_PATH
        try:
            data = yaml.safe_load(file.read_text())
        except OSError as error:
            raise ConfigError(f"cannot read: {error.strerror}", source=str(file)) from error
        except yaml.YAMLError as error:
            raise ConfigError(f"not valid YAML: {error}", source=str(file)) from error
        return cls.from_data(data, source=str(file))

    @classmethod
    def from_data(cls, data: Any, *, source: str = "<memory>") -> LibraryMap:
        """Check a map given as parsed YAML data."""
        reader = Reader(source)
        top = reader.mapping(data, "", TOP_KEYS)
        for key in ("home", "shelves", "route"):
            if key not in top:
                raise reader.fail(key, "missing")
        thickness = reader.number(
            top.get("board_thickness_m", 0.02), "board_thickness_m", low=0.0, high=0.1
        )
        stand = reader.number(
            top.get("stand_distance_m", STAND_DISTANCE_M), "stand_distance_m", low=0.3, high=1.5
        )
        raw_shelves = top["shelves"]
        if not isinstance(raw_shelves, list) or not raw_shelves:
            raise reader.fail("shelves", "expected a non-empty list")
        shelves: dict[str, Shelf] = {}
        for i, raw in enumerate(raw_shelves):
            shelf = parse_shelf(reader, raw, f"shelves[{i}]", thickness)
            if shelf.id in shelves:
                raise reader.fail(f"shelves[{i}].id", f"duplicate shelf id {shelf.id}")
            shelves[shelf.id] = shelf
        poses = {"home": reader.pose(top["home"], "home")}
        raw_poses = top.get("poses", {}) or {}
        if not isinstance(raw_poses, Mapping):
            raise reader.fail("poses", "expected a mapping of name to pose")
        for name, raw in raw_poses.items():
            if name in shelves:
                raise reader.fail(f"poses.{name}", "a pose may not share a shelf's id")
            poses[str(name)] = reader.pose(raw, f"poses.{name}")
        graph = parse_route(reader, top["route"])
        library = cls(
            str(top.get("name", "library")), shelves, poses, graph, stand, thickness, source
        )
        library._check_layout(reader)
        return library

    def _check_layout(self, reader: Reader) -> None:
        for i, shelf in enumerate(self.shelves.values()):
            if shelf.node and shelf.node not in self.graph.nodes:
                raise reader.fail(f"shelves[{i}].node", f"unknown route node {shelf.node!r}")
            for a, b in self.graph.edges:
                pa, pb = self.graph.node(a), self.graph.node(b)
                for k in range(21):
                    f = k / 20.0
                    x, y = pa[0] + f * (pb[0] - pa[0]), pa[1] + f * (pb[1] - pa[1])
                    if shelf.contains(x, y, margin_m=BASE_HALF_WIDTH_M - 0.05):
                        raise reader.fail(
                            "route.edges", f"edge {a}-{b} runs through shelf {shelf.id}"
                        )
            stand = self.stand_pose(shelf.id)
            for other in self.shelves.values():
                if other.contains(stand.x, stand.y, margin_m=0.0):
                    raise reader.fail(
                        f"shelves[{i}].pose", f"the stand pose for {shelf.id} is inside {other.id}"
                    )

    def shelf(self, shelf_id: str) -> Shelf:
        """The shelf ``shelf_id``; LibraryError naming the valid ids when there is none."""
        try:
            return self.shelves[shelf_id]
        except KeyError:
            raise LibraryError(
                f"no shelf {shelf_id!r} (the map has {', '.join(self.shelves)})"
            ) from None

    def pose(self, name: str) -> Pose2D:
        """A named pose ("home", ...) or the stand pose of a shelf."""
        if name in self.poses:
            return self.poses[name]
        if name in self.shelves:
            return self.stand_pose(name)
        raise LibraryError(
            f"no pose or shelf {name!r} (poses: {', '.join(self.poses)};"
            f" shelves: {', '.join(self.shelves)})"
        )

    @property
    def home(self) -> Pose2D:
        return self.poses["home"]

    def T_world_shelf(self, shelf_id: str, board: int) -> FloatArray:
        """Pose (4 x 4, read-only) of a board's shelf frame S in the world frame."""
        return self.shelf(shelf_id).T_world_shelf(board)

    def stand_pose(
        self, shelf_id: str, *, y_m: float = 0.0, distance_m: float | None = None
    ) -> Pose2D:
        """Where the base stands to scan a shelf: in the aisle, in front of shelf y ``y_m``.

        The base faces along the shelf (its x axis along the shelf frame's -y) with the shelf
        on its left, as the kinematics package's scan pose expects
        (`bookbot_bt.kinematics.scan.default_base`); the arm reaches to the left.

        Args:
            shelf_id: the shelf.
            y_m: position along the shelf's y axis (0 = the middle, + = left).
            distance_m: base centre to the shelf's front edge; the map's default if None.

        Returns:
            The base pose (yaw = the shelf's yaw - 90 degrees).
        """
        shelf = self.shelf(shelf_id)
        distance = self.stand_distance_m if distance_m is None else distance_m
        x, y = shelf.to_world(-distance, y_m)
        return Pose2D(x, y, _wrap(shelf.pose.yaw - math.pi / 2))

    def route(self, start: Pose2D, goal: str | Pose2D) -> list[Pose2D]:
        """The shortest way from ``start`` to ``goal`` along the route graph.

        Args:
            start: where the base is.
            goal: a shelf id (its stand pose), a named pose, or a pose.

        Returns:
            Waypoints after ``start`` (it is not repeated): each yaw is the heading of the
            line that reaches it, the last one has the goal's yaw.

        Raises:
            LibraryError: unknown goal name. NoRoute: the graph does not join them.
        """
        target = self.pose(goal) if isinstance(goal, str) else goal
        points = self.graph.path((start.x, start.y), (target.x, target.y))
        waypoints: list[Pose2D] = []
        for (x0, y0), (x1, y1) in itertools.pairwise(points):
            waypoints.append(Pose2D(x1, y1, math.atan2(y1 - y0, x1 - x0)))
        if waypoints:
            last = waypoints[-1]
            waypoints[-1] = Pose2D(last.x, last.y, _wrap(target.yaw))
        else:
            waypoints.append(target)
        return waypoints

    def route_length_m(self, start: Pose2D, goal: str | Pose2D) -> float:
        """Length of `route` in metres."""
        total, here = 0.0, start
        for waypoint in self.route(start, goal):
            total += here.distance_to(waypoint)
            here = waypoint
        return total
