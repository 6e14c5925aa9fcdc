"""The JSON forms of requests and views, as the API and the live stream send them.

A request shows who asked only to that reader (and to the operator): others see
``"reader": null`` and ``"mine": false``.
"""

from __future__ import annotations

import datetime
from collections.abc import Mapping, Sequence
from typing import Any

from bookbot_bt.library import LibraryMap
from bookbot_bt.serve.link import ShelfView
from bookbot_bt.serve.store import Request


def _iso(epoch_s: float | None) -> str | None:
    if epoch_s is None:
        return None
    moment = datetime.datetime.fromtimestamp(epoch_s, tz=datetime.timezone.utc)
    return moment.isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _round(value: float | None, digits: int = 3) -> float | None:
    return None if value is None else round(float(value), digits)


def request_json(
    request: Request,
    viewer: str | None,
    *,
    operator: bool = False,
    positions: Mapping[int, int] | None = None,
) -> dict[str, Any]:
    """A request as ``viewer`` (a reader id, or None) may see it."""
    mine = viewer is not None and request.reader == viewer
    return {
        "id": request.id,
        "state": request.state,
        "mine": mine,
        "reader": request.reader if mine or operator else None,
        "book_id": request.book_id,
        "title": request.title,
        "shelf": request.shelf,
        "board": request.board,
        "view": request.view,
        "column_px": request.column_px,
        "position_m": round(request.position_m, 4),
        "reason": request.reason or None,
        "attempts": request.attempts,
        "queue_position": (positions or {}).get(request.id),
        "created_at": _iso(request.created_at),
        "started_at": _iso(request.started_at),
        "finished_at": _iso(request.finished_at),
        "duration_clock_s": _round(request.duration_clock_s),
        "duration_wall_s": _round(request.duration_wall_s),
    }


def view_json(view: ShelfView, guesses: Sequence[tuple[str, str] | None]) -> dict[str, Any]:
    """A shelf view with each book's place in the image and its catalogue guess."""
    books = []
    for i, (book, guess) in enumerate(zip(view.books, guesses, strict=True)):
        title = guess[1] if guess else None
        books.append(
            {
                "index": i,
                "column_left": round(book.column_left, 1),
                "column_right": round(book.column_right, 1),
                "title_guess": title,
                "title_guess_or_null": title,
                "book_id_guess": guess[0] if guess else None,
                "position_m": round(book.position_m, 4),
                "thickness_m": round(book.thickness_m, 4),
                "partial": book.partial,
            }
        )
    return {
        "shelf": view.shelf,
        "board": view.board,
        "view": view.id,
        "image_url": f"/api/views/{view.id}.png",
        "width_px": view.width_px,
        "height_px": view.height_px,
        "clock_s": round(view.clock_s, 3),
        "books": books,
    }


def map_json(library: LibraryMap) -> dict[str, Any]:
    """The floor plan for the page's map: shelves, named poses, the aisles' graph (m)."""
    return {
        "name": library.name,
        "shelves": [
            {
                "id": shelf.id,
                "boards": len(shelf.boards),
                "length_m": shelf.length_m,
                "footprint": [[round(x, 4), round(y, 4)] for x, y in shelf.footprint()],
            }
            for shelf in library.shelves.values()
        ],
        "poses": {
            name: {"x_m": pose.x, "y_m": pose.y, "theta_rad": pose.yaw}
            for name, pose in library.poses.items()
        },
        "graph": {
            "nodes": {name: [x, y] for name, (x, y) in library.graph.nodes.items()},
            "edges": [list(edge) for edge in library.graph.edges],
        },
    }
