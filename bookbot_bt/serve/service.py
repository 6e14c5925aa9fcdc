"""`Service`: the store, one robot link and the live hub, and the queue between them.

A dispatcher thread hands the oldest queued request to the robot whenever it is idle;
the robot's events end requests in the store and go out to the live streams. Everything a
reader may do passes through here, with the checks the API promises (`ServiceError`
carries the HTTP status the app answers with).
"""

from __future__ import annotations

import collections
import logging
import threading
import time
from dataclasses import dataclass
from typing import Any

from bookbot_bt.library import LibraryMap
from bookbot_bt.serve.hub import Hub
from bookbot_bt.serve.link import (
    Job,
    JobUpdate,
    LinkEvent,
    RobotLink,
    RobotState,
    ShelfView,
    Target,
    ViewBook,
)
from bookbot_bt.serve.render import request_json, view_json
from bookbot_bt.serve.store import Request, Store

LOGGER = logging.getLogger("bookbot.serve")

#: Open requests (queued or running) one reader may hold.
MAX_OPEN_PER_READER = 3

#: Shelf views kept for clicks and images (the newest ones).
KEPT_VIEWS = 8

#: Slack (px) around a book's columns within which a click still names it.
CLICK_SLACK_PX = 3.0


class ServiceError(Exception):
    """A refusal, with the HTTP status that says why."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


@dataclass(frozen=True)
class ServiceOptions:
    max_open: int = MAX_OPEN_PER_READER
    dispatch_poll_s: float = 0.5


class Service:
    """The remote-browsing service over one robot."""

    def __init__(
        self,
        store: Store,
        link: RobotLink,
        library: LibraryMap,
        options: ServiceOptions | None = None,
    ) -> None:
        self.store = store
        self.link = link
        self.library = library
        self.options = options or ServiceOptions()
        self.hub = Hub()
        self._views: collections.OrderedDict[int, ShelfView] = collections.OrderedDict()
        self._lock = threading.Lock()
        self._kick = threading.Event()
        self._stop = threading.Event()
        self._changed = threading.Condition()
        self._thread = threading.Thread(target=self._dispatch, name="bookbot-queue", daemon=True)
        self.interrupted: list[int] = []
        self._on_loan: dict[str, int] = {}  # book id -> the request that delivered it

    # --- life -------------------------------------------------------------------------
    def start(self) -> None:
        """Recover the store, subscribe to the robot, start handing out requests."""
        self.interrupted = self.store.recover()
        for request_id in self.interrupted:
            LOGGER.warning("request %d was running when the server stopped: failed", request_id)
        self.link.subscribe(self._on_event)
        view = self.link.latest_view()
        if view is not None:
            self._keep(view)
        self.hub.publish("robot", self.robot_json())
        self._thread.start()

    def stop(self) -> None:
        """Stop handing out requests, then close the robot (a running job is halted)."""
        self._stop.set()
        self._kick.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)
        self.link.close()

    # --- the queue ----------------------------------------------------------------------
    def _dispatch(self) -> None:
        while not self._stop.is_set():
            self._kick.wait(self.options.dispatch_poll_s)
            self._kick.clear()
            if self._stop.is_set():
                return
            try:
                self._hand_out()
            except Exception:
                LOGGER.exception("the dispatcher failed")

    def _hand_out(self) -> None:
        state = self.link.state()
        if state.mode != "idle":
            return
        request = self.store.next_queued()
        while request is not None and request.book_id in self._on_loan:
            # Handed over at the desk since this server started: not on its shelf now.
            reason = f"on loan: delivered by request {self._on_loan[request.book_id]}"
            if self.store.cancel_queued(request.id, reason, state="failed"):
                self._request_changed(request.id)
            request = self.store.next_queued()
        if request is None or not self.store.mark_running(request.id):
            return
        target = Target(request.shelf, request.board, request.position_m)
        if self.link.submit(Job(request.id, target)):
            self._request_changed(request.id)
            return
        # The robot was halted or taken meanwhile: nothing started, the request waits.
        self.store.requeue(request.id)

    def _on_event(self, event: LinkEvent) -> None:
        if isinstance(event, JobUpdate):
            if event.phase == "delivered":
                delivered = self.store.request(event.request_id)
                if delivered is not None and delivered.book_id is not None:
                    self._on_loan[delivered.book_id] = event.request_id
            if event.phase != "running":
                self.store.finish(
                    event.request_id,
                    event.phase,
                    reason=event.reason,
                    attempts=event.attempts,
                    duration_clock_s=event.duration_clock_s,
                    duration_wall_s=event.duration_wall_s,
                )
            self._request_changed(event.request_id)
        elif isinstance(event, RobotState):
            self.hub.publish("robot", self.robot_json(event))
            if event.mode == "idle":
                self._kick.set()
        elif isinstance(event, ShelfView):
            self._keep(event)
            self.hub.publish("view", self.view_json(event))
        with self._changed:
            self._changed.notify_all()

    def _request_changed(self, request_id: int) -> None:
        """Publish the request and every queued one (their places in the queue moved)."""
        positions = self.store.queue_positions()
        for other in sorted({request_id, *positions}):
            request = self.store.request(other)
            if request is not None:
                self.hub.publish("request", (request, positions))

    def wait_for(self, check: Any, timeout_s: float) -> bool:
        """Block until ``check()`` is true (re-checked at every robot event) or time is up."""
        deadline = time.monotonic() + timeout_s
        with self._changed:
            while not check():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._changed.wait(min(left, 0.1))
        return True

    # --- what readers do ----------------------------------------------------------------
    def request_book(self, reader: str, book_id: str) -> Request:
        book = self.store.book(book_id)
        if book is None:
            raise ServiceError(404, f"no book {book_id!r} in the catalogue")
        return self._add(
            reader,
            shelf=book.shelf,
            board=book.board,
            position_m=book.position_m,
            book_id=book.id,
            title=book.title,
        )

    def request_click(
        self, reader: str, shelf: str, board: int, view_id: int, column_px: float
    ) -> Request:
        with self._lock:
            view = self._views.get(view_id)
        if view is None:
            raise ServiceError(404, f"no view {view_id} (views kept: {self.kept_views()})")
        if (view.shelf, view.board) != (shelf, board):
            raise ServiceError(
                422, f"view {view_id} shows {view.shelf}/{view.board}, not {shelf}/{board}"
            )
        if not 0.0 <= column_px <= view.width_px - 1:
            raise ServiceError(422, f"column_px must be 0 to {view.width_px - 1}")
        book = _book_under(view.books, column_px)
        if book is None:
            raise ServiceError(404, f"no book under column {column_px:.0f} of view {view_id}")
        guess = self.title_guess(shelf, board, book)
        return self._add(
            reader,
            shelf=shelf,
            board=board,
            position_m=book.position_m,
            book_id=guess[0] if guess else None,
            title=guess[1] if guess else "",
            view=view_id,
            column_px=column_px,
        )

    def _add(self, reader: str, **fields: Any) -> Request:
        request = self.store.add_request(reader, max_open=self.options.max_open, **fields)
        if request is None:
            raise ServiceError(
                429, f"a reader may hold {self.options.max_open} open requests at a time"
            )
        self._request_changed(request.id)
        self._kick.set()
        return request

    def cancel(self, request_id: int, reader: str | None, operator: bool = False) -> Request:
        """Cancel a queued request, or halt a running one safely (every terminate() runs)."""
        request = self.store.request(request_id)
        if request is None:
            raise ServiceError(404, f"no request {request_id}")
        if not operator and request.reader != reader:
            raise ServiceError(403, f"request {request_id} is not yours")
        who = "the operator" if operator else "the reader"
        if request.state == "queued":
            if self.store.cancel_queued(request_id, f"cancelled by {who}"):
                self._request_changed(request_id)
                return self._found(request_id)
            request = self._found(request_id)  # the robot took it meanwhile
        if request.state != "running":
            raise ServiceError(409, f"request {request_id} is already {request.state}")
        # Handed to the robot: it halts the job (every terminate() runs) and reports it.
        self.wait_for(lambda: self.link.cancel(request_id), 2.0)
        self.wait_for(lambda: not self._found(request_id).open, 10.0)
        return self._found(request_id)

    def _found(self, request_id: int) -> Request:
        request = self.store.request(request_id)
        if request is None:
            raise ServiceError(404, f"no request {request_id}")
        return request

    def halt(self, reason: str) -> dict[str, Any]:
        self.link.halt(reason)
        self.wait_for(lambda: self.link.state().mode == "halted", 5.0)
        return self.robot_json()

    def resume(self) -> dict[str, Any]:
        self.link.resume()
        self.wait_for(lambda: self.link.state().mode != "halted", 5.0)
        self._kick.set()
        return self.robot_json()

    # --- what readers see ---------------------------------------------------------------
    def robot_json(self, state: RobotState | None = None) -> dict[str, Any]:
        state = state or self.link.state()
        data = state.as_json()
        request = self.store.request(state.request_id) if state.request_id is not None else None
        data["request"] = request_json(request, None) if request is not None else None
        return data

    def latest_view(self) -> ShelfView | None:
        with self._lock:
            return next(reversed(self._views.values()), None)

    def view(self, view_id: int) -> ShelfView | None:
        with self._lock:
            return self._views.get(view_id)

    def kept_views(self) -> list[int]:
        with self._lock:
            return list(self._views)

    def view_json(self, view: ShelfView) -> dict[str, Any]:
        guesses = [self.title_guess(view.shelf, view.board, book) for book in view.books]
        return view_json(view, guesses)

    def title_guess(self, shelf: str, board: int, book: ViewBook) -> tuple[str, str] | None:
        """The catalogue entry (id, title) shelved nearest the book, if within its width."""
        entries = self.store.books_on(shelf, board)
        if not entries:
            return None
        nearest = min(entries, key=lambda e: abs(e.position_m - book.position_m))
        if abs(nearest.position_m - book.position_m) > max(0.5 * book.thickness_m, 0.006):
            return None
        return nearest.id, nearest.title

    def _keep(self, view: ShelfView) -> None:
        with self._lock:
            self._views[view.id] = view
            while len(self._views) > KEPT_VIEWS:
                self._views.popitem(last=False)


def _book_under(books: tuple[ViewBook, ...], column_px: float) -> ViewBook | None:
    best, best_px = None, CLICK_SLACK_PX
    for book in books:
        if book.column_left <= column_px <= book.column_right:
            return book
        off = min(abs(column_px - book.column_left), abs(column_px - book.column_right))
        if off <= best_px:
            best, best_px = book, off
    return best
