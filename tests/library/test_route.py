"""Route planning along the graph: shortest paths, projections, unconnected parts."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.library import LibraryMap, NoRoute, RouteGraph

SQUARE = RouteGraph(
    {"a": (0.0, 0.0), "b": (4.0, 0.0), "c": (4.0, 1.0), "d": (0.0, 1.0)},
    [("a", "b"), ("b", "c"), ("c", "d"), ("d", "a")],
)


def _length(points: list[tuple[float, float]]) -> float:
    return sum(math.dist(p, q) for p, q in itertools.pairwise(points))


def test_path_takes_the_shorter_way_round_a_loop() -> None:
    # from near a to near c: via d (1 + 4) ties with via b (4 + 1); from (0.5, 0) it is b
    path = SQUARE.path((0.5, -0.2), (3.9, 1.3))
    assert path[0] == (0.5, -0.2) and path[-1] == (3.9, 1.3)
    assert (4.0, 0.0) in path
    assert _length(path) == pytest.approx(0.2 + 3.5 + 1.0 + 0.1 + 0.3)


def test_start_and_goal_on_one_edge_go_straight() -> None:
    path = SQUARE.path((1.0, 0.1), (3.0, -0.1))
    assert path == [(1.0, 0.1), (1.0, 0.0), (3.0, 0.0), (3.0, -0.1)]


def test_unconnected_graph_has_no_route() -> None:
    graph = RouteGraph(
        {"a": (0.0, 0.0), "b": (1.0, 0.0), "c": (5.0, 5.0), "d": (6.0, 5.0)},
        [("a", "b"), ("c", "d")],
    )
    with pytest.raises(NoRoute):
        graph.path((0.5, 0.0), (5.5, 5.0))


def test_graph_paths_are_never_longer_than_another_graph_walk() -> None:
    # Invariant on seeded random start/goal pairs: the path is no longer than going through
    # any single node (projection -> node -> projection is always a valid walk when the
    # node lies on a shortest walk), and it is at least the straight-line distance.
    lib = LibraryMap.load()
    rng = np.random.default_rng(3)
    for _ in range(200):
        start = (float(rng.uniform(0, 5)), float(rng.uniform(-3.5, 0.8)))
        goal = (float(rng.uniform(0, 5)), float(rng.uniform(-3.5, 0.8)))
        path = lib.graph.path(start, goal)
        length = _length(path)
        assert length >= math.dist(start, goal) - 1e-9
        ps, pg = lib.graph.nearest(start), lib.graph.nearest(goal)
        for node in lib.graph.nodes:
            via = lib.graph.path(lib.graph.node(node), goal)
            first = lib.graph.path(start, lib.graph.node(node))
            assert length <= _length(first) + _length(via) + 1e-9
        assert math.dist(path[1], ps.point) < 1e-3 or ps.distance_m < 1e-3
        assert math.dist(path[-2], pg.point) < 1e-3 or pg.distance_m < 1e-3


def test_route_from_c2_to_a1_uses_the_west_cross_aisle() -> None:
    lib = LibraryMap.load()
    path = lib.route(lib.stand_pose("C2"), "A1")
    corners = [(p.x, p.y) for p in path]
    assert (0.3, -2.8) in corners and (0.3, 0.0) in corners
    assert (4.7, 0.0) not in corners
    # each yaw but the last is the heading of the line that reaches the waypoint
    here = lib.stand_pose("C2")
    for waypoint in path[:-1]:
        heading = math.atan2(waypoint.y - here.y, waypoint.x - here.x)
        assert waypoint.yaw == pytest.approx(heading)
        here = waypoint


def test_route_to_a_pose_off_the_graph() -> None:
    lib = LibraryMap.load()
    goal = Pose2D(2.0, 0.3, 1.0)
    path = lib.route(lib.home, goal)
    assert path[-1] == goal
    assert lib.route_length_m(lib.home, goal) == pytest.approx(1.7 + 0.3)
