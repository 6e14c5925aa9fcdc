"""The library map: shelves and their boards, named poses, the aisles' route graph.

Shared by the simulation (`bookbot_bt.drivers.sim`) and the `navigate` skill.
Frames: docs/frames.md.
"""

from bookbot_bt.library.books import BookSpec
from bookbot_bt.library.errors import LibraryError, NoRoute
from bookbot_bt.library.graph import Projection, RouteGraph
from bookbot_bt.library.map import DEFAULT_PATH, LibraryMap
from bookbot_bt.library.shelf import Board, Shelf

__all__ = [
    "DEFAULT_PATH",
    "Board",
    "BookSpec",
    "LibraryError",
    "LibraryMap",
    "NoRoute",
    "Projection",
    "RouteGraph",
    "Shelf",
]
