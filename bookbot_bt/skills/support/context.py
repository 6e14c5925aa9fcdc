"""The run's shared read-only data that skills load once: the library map, the sensor.

Both come from the robot config handed to the tree at setup (``config.library_path``,
``config.sensor_path``); each file is read once per process and shared by every node.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bookbot_bt.skills.support.steps import SkillFailed

if TYPE_CHECKING:
    from bookbot_bt.library import LibraryMap
    from bookbot_bt.perception.sensor import SensorModel
    from bookbot_bt.skills.support.planner import ShelfPlace


def library_map(config: Any) -> LibraryMap:
    """The library map of the run's config (the shipped one when there is no config)."""
    path = getattr(config, "library_path", None)
    return _library(str(path) if path is not None else None)


def sensor_model(config: Any) -> SensorModel:
    """The sensor description of the run's config (the shipped one when there is none)."""
    path = getattr(config, "sensor_path", None)
    if path is None:
        from bookbot_bt.config import DATA_DIR

        path = DATA_DIR / "sensor.yaml"
    return _sensor(str(path))


@lru_cache(maxsize=8)
def _library(path: str | None) -> LibraryMap:
    from bookbot_bt.library import LibraryMap

    return LibraryMap.load(Path(path) if path is not None else None)


@lru_cache(maxsize=8)
def _sensor(path: str) -> SensorModel:
    from bookbot_bt.perception.sensor import SensorModel

    return SensorModel.from_yaml(path)


def shelf_place(config: Any, shelf_id: str, board: int) -> ShelfPlace:
    """The board of the map as the planner's collision model needs it."""
    from bookbot_bt.skills.support.planner import ShelfPlace

    shelf = library_map(config).shelf(shelf_id)
    return ShelfPlace(
        T_world_shelf=shelf.T_world_shelf(board),
        length_m=shelf.length_m,
        depth_m=shelf.depth_m,
        clearance_m=shelf.board(board).clearance_m,
    )


def require(value: Any, what: str) -> Any:
    """``value`` when it is set; else `SkillFailed` saying which input is missing."""
    if value is None:
        raise SkillFailed(f"no {what} on the blackboard (did an earlier skill run?)")
    return value
