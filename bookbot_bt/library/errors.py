"""The library map's branch of the exception tree."""

from __future__ import annotations

from bookbot_bt.errors import BookbotError


class LibraryError(BookbotError):
    """A question the library map cannot answer (an unknown shelf, board or pose)."""


class NoRoute(LibraryError):
    """No path joins the start and the goal along the route graph."""

    def __init__(self, message: str, *, start: str = "", goal: str = "") -> None:
        self.start = start
        self.goal = goal
        super().__init__(message)
