"""Shelf views for readers: the scan's laser-off frame, rectified, with each book outlined.

The worker keeps the camera's latest frames (`FrameTap`); when a scan writes its views and
books to the blackboard, `make_view` picks the view that shows the most whole books,
projects every book found into it (as `locate_spine`'s ``by: column`` does, so a click on
the image names the same book the robot would take) and draws their outlines.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from bookbot_bt.serve.link import ShelfView, ViewBook

#: Frames kept by the tap: enough for a scan of several views at two distances.
KEPT_FRAMES = 48

#: Outline colours (BGR): whole books, books cut by the image border.
WHOLE = (40, 200, 255)
PARTIAL = (60, 120, 255)


class FrameTap:
    """A camera that keeps a copy of the frames it hands out (a camera proxy)."""

    def __init__(self, camera: Any) -> None:
        self.camera = camera
        self.frames: collections.deque[Any] = collections.deque(maxlen=KEPT_FRAMES)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.camera, name)

    def capture(self) -> Any:
        frame = self.camera.capture()
        self.frames.append(frame)
        return frame

    def request(self) -> Any:
        """The camera's frame request; its frame is kept when the skill takes it."""
        request = self.camera.request()
        request.on_result(self.frames.append)
        return request

    def scene_after(self, stamp_s: float) -> Any:
        """The first laser-off frame taken at or after ``stamp_s`` (None when none is kept)."""
        for frame in self.frames:
            if not frame.laser_on and frame.stamp_s >= stamp_s - 1e-9:
                return frame
        return None


def book_columns(book: Any, view: Any, fx: float, cx: float) -> tuple[float, float]:
    """Rectified image columns of a shelf book's spine edges in a view (left < right)."""
    T = np.linalg.inv(view.T_shelf_camera)
    cols = []
    for y_m in (book.y_left_m, book.y_right_m):
        p = T @ np.array([book.spine_x_m, y_m, 0.0, 1.0])
        cols.append(cx - fx * float(p[1]) / float(p[0]))
    return min(cols), max(cols)


def books_in_view(books: Sequence[Any], view: Any, sensor: Any) -> list[ViewBook]:
    """The books whose spine lies (at least partly) inside the view, left to right."""
    fx, cx, width = float(sensor.fx), float(sensor.cx), int(sensor.width)
    found = []
    for book in books:
        left, right = book_columns(book, view, fx, cx)
        if not (math.isfinite(left) and math.isfinite(right)) or right < 0 or left > width - 1:
            continue
        cut = left < 0 or right > width - 1 or bool(book.partial)
        found.append(
            ViewBook(
                column_left=max(0.0, left),
                column_right=min(float(width - 1), right),
                position_m=float(book.y_center_m),
                thickness_m=float(book.thickness_m),
                partial=cut,
            )
        )
    return sorted(found, key=lambda b: b.column_left)


def make_view(
    view_id: int,
    shelf: str,
    board: int,
    views: Sequence[Any],
    books: Sequence[Any],
    tap: FrameTap,
    sensor: Any,
) -> ShelfView | None:
    """The reader's view of a scan, or None when no frame of it was kept."""
    best: tuple[int, Any, Any] | None = None
    for view in views:
        frame = tap.scene_after(float(view.stamp_s))
        if frame is None:
            continue
        whole = sum(1 for b in books_in_view(books, view, sensor) if not b.partial)
        if best is None or whole > best[0]:
            best = (whole, view, frame)
    if best is None:
        return None
    _, view, frame = best
    found = books_in_view(books, view, sensor)
    image = outline(sensor.undistort(frame.image), found)
    import cv2

    ok, png = cv2.imencode(".png", image)
    if not ok:  # pragma: no cover - OpenCV encodes any 8-bit image
        return None
    return ShelfView(
        id=view_id,
        shelf=shelf,
        board=board,
        png=png.tobytes(),
        width_px=int(image.shape[1]),
        height_px=int(image.shape[0]),
        books=tuple(found),
        clock_s=float(frame.stamp_s),
    )


def outline(grey: Any, books: Sequence[ViewBook]) -> Any:
    """A colour copy of ``grey`` with each book's spine band outlined and numbered."""
    import cv2

    out = cv2.cvtColor(np.ascontiguousarray(grey), cv2.COLOR_GRAY2BGR)
    height = out.shape[0]
    top, bottom = int(0.04 * height), int(0.96 * height)
    for i, book in enumerate(books):
        colour = PARTIAL if book.partial else WHOLE
        left, right = round(book.column_left), round(book.column_right)
        cv2.rectangle(out, (left, top), (right, bottom), colour, 2)
        cv2.putText(
            out,
            str(i),
            (left + 3, top + 16),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.45,
            colour,
            1,
            cv2.LINE_AA,
        )
    return out
