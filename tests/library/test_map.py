"""The library map: loading, checks that name the key, stand poses and shelf frames."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.errors import ConfigError
from bookbot_bt.library import DEFAULT_PATH, LibraryError, LibraryMap


def _data() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(DEFAULT_PATH.read_text())
    return data


def test_default_library_has_shelves_boards_and_home() -> None:
    lib = LibraryMap.load()
    assert {"A1", "A2", "A3", "B1"} <= set(lib.shelves)
    for shelf in lib.shelves.values():
        heights = [board.height_m for board in shelf.boards]
        assert heights == sorted(heights)
        assert heights[0] >= 0.4 and heights[-1] <= 1.1
        assert all(board.clearance_m > 0.379 for board in shelf.boards)  # room above A4
    assert lib.pose("home") == lib.home


def test_listed_books_are_read_in_metres_and_radians() -> None:
    board = LibraryMap.load().shelf("B3").board(0)
    assert len(board.books) == 11
    assert board.books[0].thickness_m == pytest.approx(0.032)
    assert board.books[0].title == "Atlas"
    assert board.books[3].lean == pytest.approx(math.radians(12))


def test_shelf_frame_axes_follow_the_frames_doc() -> None:
    lib = LibraryMap.load()
    T = lib.T_world_shelf("A1", 1)
    assert not T.flags.writeable
    shelf = lib.shelf("A1")
    # origin at the middle of the front edge, on the board's top surface
    assert T[:3, 3] == pytest.approx([shelf.pose.x, shelf.pose.y, 0.80])
    # x into the shelf: A1 faces +y in the world, so into the shelf is +y
    assert T[:3, 0] == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)
    assert T[:3, 2] == pytest.approx([0.0, 0.0, 1.0])
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)


def test_stand_pose_has_the_shelf_on_the_left_at_the_stand_distance() -> None:
    lib = LibraryMap.load()
    shelf = lib.shelf("B2")
    stand = lib.stand_pose("B2", y_m=0.2)
    sx, sy = shelf.to_shelf(stand.x, stand.y)
    assert sx == pytest.approx(-lib.stand_distance_m)
    assert sy == pytest.approx(0.2)
    # the base's left (+y) points into the shelf
    left = (-math.sin(stand.yaw), math.cos(stand.yaw))
    into = (math.cos(shelf.pose.yaw), math.sin(shelf.pose.yaw))
    assert left[0] * into[0] + left[1] * into[1] == pytest.approx(1.0)


def test_unknown_shelf_names_the_valid_ones() -> None:
    with pytest.raises(LibraryError, match="A1"):
        LibraryMap.load().shelf("Z9")


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d["shelves"][0].pop("depth_m"), "shelves[0].depth_m"),
        (lambda d: d["shelves"][1].update(boards_m=[0.8, 0.5]), "shelves[1].boards_m[1]"),
        (lambda d: d["shelves"][0].update(colour="red"), "shelves[0].colour"),
        (lambda d: d["route"]["edges"].append(["desk", "nowhere"]), "route.edges[10]"),
        (lambda d: d["shelves"][5]["books"][0][1].update(thickness_mm=70), "shelves[5].books.0[1]"),
        (lambda d: d["home"].update(x_m="left"), "home.x_m"),
        (lambda d: d["route"]["nodes"].update(island=[9.0, 9.0]), "route.nodes.island"),
    ],
)
def test_bad_maps_name_the_key(edit: Any, key: str) -> None:
    data = _data()
    edit(data)
    with pytest.raises(ConfigError) as caught:
        LibraryMap.from_data(data, source="lib.yaml")
    assert caught.value.key == key
    assert "lib.yaml" in str(caught.value)


def test_an_edge_through_a_shelf_is_refused() -> None:
    data = _data()
    data["route"]["nodes"]["north"] = [1.5, 2.0]
    data["route"]["edges"].append(["a1", "north"])
    with pytest.raises(ConfigError, match="runs through shelf A1"):
        LibraryMap.from_data(data)


def test_missing_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        LibraryMap.load(tmp_path / "none.yaml")


def test_route_ends_at_the_goal_with_its_yaw() -> None:
    lib = LibraryMap.load()
    path = lib.route(Pose2D(0.3, 0.0, 0.0), "A3")
    assert path[-1] == lib.stand_pose("A3")
    assert [(p.x, p.y) for p in path[:-1]] == [(1.5, 0.0), (2.5, 0.0), (3.5, 0.0)]
