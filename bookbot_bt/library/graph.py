"""The aisles as a route graph: named nodes on the floor plan joined by straight edges.

The base drives only along the edges (and along the short straight lines that join a start
or goal pose to its nearest point on an edge). `RouteGraph.path` is Dijkstra's shortest
path over the graph with the start and goal spliced in at their projections.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from bookbot_bt.library.errors import NoRoute

Point = tuple[float, float]


@dataclass(frozen=True)
class Projection:
    """The nearest point of an edge to a query point."""

    edge: tuple[str, str]
    point: Point
    fraction: float  # 0 at edge[0], 1 at edge[1]
    distance_m: float


def _project(p: Point, a: Point, b: Point) -> tuple[Point, float, float]:
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    f = 0.0 if length2 == 0.0 else ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2
    f = min(1.0, max(0.0, f))
    q = (ax + f * dx, ay + f * dy)
    return q, f, math.hypot(p[0] - q[0], p[1] - q[1])


class RouteGraph:
    """Undirected graph of aisle nodes (name -> (x, y) in metres) and straight edges."""

    def __init__(self, nodes: Mapping[str, Point], edges: Sequence[tuple[str, str]]) -> None:
        self._nodes = {name: (float(p[0]), float(p[1])) for name, p in nodes.items()}
        self._edges = tuple((a, b) for a, b in edges)
        self._adjacent: dict[str, list[tuple[str, float]]] = {name: [] for name in self._nodes}
        for a, b in self._edges:
            length = self.edge_length(a, b)
            self._adjacent[a].append((b, length))
            self._adjacent[b].append((a, length))

    @property
    def nodes(self) -> Mapping[str, Point]:
        return dict(self._nodes)

    @property
    def edges(self) -> tuple[tuple[str, str], ...]:
        return self._edges

    def node(self, name: str) -> Point:
        return self._nodes[name]

    def edge_length(self, a: str, b: str) -> float:
        pa, pb = self._nodes[a], self._nodes[b]
        return math.hypot(pb[0] - pa[0], pb[1] - pa[1])

    def nearest(self, p: Point) -> Projection:
        """The point of the graph's edges nearest to ``p`` (ties: the first edge listed)."""
        best: Projection | None = None
        for a, b in self._edges:
            q, f, d = _project(p, self._nodes[a], self._nodes[b])
            if best is None or d < best.distance_m - 1e-12:
                best = Projection((a, b), q, f, d)
        if best is None:
            raise NoRoute("the route graph has no edges")
        return best

    def path(self, start: Point, goal: Point) -> list[Point]:
        """Shortest polyline from ``start`` to ``goal`` along the graph.

        The polyline begins with ``start``, goes to its projection on the nearest edge,
        along edges to the goal's projection, and ends with ``goal``. Points closer than
        1 mm to their predecessor are dropped.
        """
        ps, pg = self.nearest(start), self.nearest(goal)
        points = self._graph_path(ps, pg)
        out: list[Point] = []
        for point in (start, *points, goal):
            if not out or math.hypot(point[0] - out[-1][0], point[1] - out[-1][1]) > 1e-3:
                out.append(point)
        return out

    def _graph_path(self, ps: Projection, pg: Projection) -> list[Point]:
        if set(ps.edge) == set(pg.edge):
            return [ps.point, pg.point]
        start, goal = "\0start", "\0goal"
        adjacent: dict[str, list[tuple[str, float]]] = {
            name: list(links) for name, links in self._adjacent.items()
        }
        adjacent[start] = []
        adjacent[goal] = []
        for tag, proj in ((start, ps), (goal, pg)):
            a, b = proj.edge
            length = self.edge_length(a, b)
            for node, cost in ((a, proj.fraction * length), (b, (1.0 - proj.fraction) * length)):
                adjacent[tag].append((node, cost))
                adjacent[node].append((tag, cost))
        where = {**self._nodes, start: ps.point, goal: pg.point}
        distance = {start: 0.0}
        previous: dict[str, str] = {}
        queue = [(0.0, start)]
        done: set[str] = set()
        while queue:
            cost, name = heapq.heappop(queue)
            if name in done:
                continue
            done.add(name)
            if name == goal:
                break
            for other, step in adjacent[name]:
                new = cost + step
                if new < distance.get(other, math.inf) - 1e-12:
                    distance[other] = new
                    previous[other] = name
                    heapq.heappush(queue, (new, other))
        if goal not in done:
            raise NoRoute("the start and the goal lie on unconnected parts of the route graph")
        chain = [goal]
        while chain[-1] != start:
            chain.append(previous[chain[-1]])
        return [where[name] for name in reversed(chain)]

    def components(self) -> list[set[str]]:
        """The connected parts of the graph (a well-formed map has one)."""
        seen: set[str] = set()
        parts: list[set[str]] = []
        for name in self._nodes:
            if name in seen:
                continue
            part: set[str] = set()
            stack = [name]
            while stack:
                node = stack.pop()
                if node in part:
                    continue
                part.add(node)
                stack.extend(other for other, _ in self._adjacent[node])
            seen |= part
            parts.append(part)
        return parts
