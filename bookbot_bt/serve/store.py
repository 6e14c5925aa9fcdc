"""The service's data in SQLite (stdlib `sqlite3`, parameterised queries only).

Three tables: the catalogue, the readers' sessions, and the requests. Every write is one
transaction, committed before the call returns, so a killed server loses nothing; on
opening, a request that was ``running`` when the server stopped becomes ``failed`` with
reason ``interrupted`` (never lost, never silently retried). One connection serves the
web server's and the robot's threads, behind a lock.
"""

from __future__ import annotations

import sqlite3
import threading
import time
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bookbot_bt.library.catalogue import CatalogueEntry

SCHEMA = """
CREATE TABLE IF NOT EXISTS catalogue (
    id TEXT PRIMARY KEY,
    title TEXT NOT NULL,
    author TEXT NOT NULL,
    call_number TEXT NOT NULL,
    shelf TEXT NOT NULL,
    board INTEGER NOT NULL,
    position_m REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS sessions (
    token_hash TEXT PRIMARY KEY,
    reader TEXT NOT NULL UNIQUE,
    csrf TEXT NOT NULL,
    name TEXT NOT NULL DEFAULT '',
    created_at REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS requests (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    reader TEXT NOT NULL,
    book_id TEXT,
    title TEXT NOT NULL DEFAULT '',
    shelf TEXT NOT NULL,
    board INTEGER NOT NULL,
    view INTEGER,
    column_px REAL,
    position_m REAL NOT NULL,
    state TEXT NOT NULL CHECK (state IN ('queued', 'running', 'delivered', 'failed', 'cancelled')),
    reason TEXT NOT NULL DEFAULT '',
    attempts INTEGER NOT NULL DEFAULT 0,
    created_at REAL NOT NULL,
    started_at REAL,
    finished_at REAL,
    duration_clock_s REAL,
    duration_wall_s REAL
);
CREATE INDEX IF NOT EXISTS requests_state ON requests (state, id);
CREATE INDEX IF NOT EXISTS requests_reader ON requests (reader, state);
"""

OPEN_STATES = ("queued", "running")
END_STATES = ("delivered", "failed", "cancelled")


@dataclass(frozen=True)
class Session:
    """A reader's session: the reader's id, the CSRF token, an optional display name."""

    reader: str
    csrf: str
    name: str = ""


@dataclass(frozen=True)
class Request:
    """One row of the requests table."""

    id: int
    reader: str
    book_id: str | None
    title: str
    shelf: str
    board: int
    view: int | None
    column_px: float | None
    position_m: float
    state: str
    reason: str
    attempts: int
    created_at: float
    started_at: float | None
    finished_at: float | None
    duration_clock_s: float | None
    duration_wall_s: float | None

    @property
    def open(self) -> bool:
        return self.state in OPEN_STATES


def _fold(text: Any) -> str:
    return str(text).casefold() if text is not None else ""


class Store:
    """The SQLite database of one service (a file, or ``:memory:``)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        self._lock = threading.RLock()
        self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
        self._db.row_factory = sqlite3.Row
        self._db.create_function("fold", 1, _fold, deterministic=True)
        with self._lock:
            if self.path != ":memory:":
                self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=FULL")
            self._db.executescript(SCHEMA)

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield self._db
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            self._db.execute("COMMIT")

    def close(self) -> None:
        with self._lock:
            self._db.close()

    # --- start-up -----------------------------------------------------------------------
    def recover(self) -> list[int]:
        """Requests left ``running`` by a server that stopped become failed/interrupted."""
        with self._transaction() as db:
            rows = db.execute("SELECT id FROM requests WHERE state = 'running'").fetchall()
            db.execute(
                "UPDATE requests SET state = 'failed', reason = 'interrupted', finished_at = ?"
                " WHERE state = 'running'",
                (time.time(),),
            )
        return [int(row["id"]) for row in rows]

    # --- the catalogue ----------------------------------------------------------------
    def replace_catalogue(self, entries: Iterable[CatalogueEntry], *, prune: bool = False) -> int:
        """Put ``entries`` in the catalogue (an entry with a known id is updated); with
        ``prune`` the entries not among them are removed (requests keep their copy)."""
        rows = [
            (e.id, e.title, e.author, e.call_number, e.shelf, e.board, e.position_m)
            for e in entries
        ]
        with self._transaction() as db:
            if prune:
                db.execute("DELETE FROM catalogue")
            db.executemany(
                "INSERT INTO catalogue (id, title, author, call_number, shelf, board, position_m)"
                " VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (id) DO UPDATE SET"
                " title = excluded.title, author = excluded.author,"
                " call_number = excluded.call_number, shelf = excluded.shelf,"
                " board = excluded.board, position_m = excluded.position_m",
                rows,
            )
        return len(rows)

    def catalogue_size(self) -> int:
        with self._lock:
            return int(self._db.execute("SELECT COUNT(*) FROM catalogue").fetchone()[0])

    def search(self, q: str, limit: int, offset: int) -> tuple[int, list[CatalogueEntry]]:
        """Entries whose title, author or call number holds ``q`` (any case); all for ''."""
        pattern = "%" + _escape_like(q.casefold()) + "%"
        where = (
            "fold(title) LIKE ?1 ESCAPE '\\' OR fold(author) LIKE ?1 ESCAPE '\\'"
            " OR fold(call_number) LIKE ?1 ESCAPE '\\'"
        )
        with self._lock:
            total = self._db.execute(
                f"SELECT COUNT(*) FROM catalogue WHERE {where}", (pattern,)
            ).fetchone()[0]
            rows = self._db.execute(
                f"SELECT * FROM catalogue WHERE {where} ORDER BY shelf, board, position_m DESC,"
                " id LIMIT ?2 OFFSET ?3",
                (pattern, limit, offset),
            ).fetchall()
        return int(total), [_entry(row) for row in rows]

    def book(self, book_id: str) -> CatalogueEntry | None:
        with self._lock:
            row = self._db.execute("SELECT * FROM catalogue WHERE id = ?", (book_id,)).fetchone()
        return _entry(row) if row is not None else None

    def books_on(self, shelf: str, board: int) -> list[CatalogueEntry]:
        with self._lock:
            rows = self._db.execute(
                "SELECT * FROM catalogue WHERE shelf = ? AND board = ?", (shelf, board)
            ).fetchall()
        return [_entry(row) for row in rows]

    # --- sessions -----------------------------------------------------------------------
    def add_session(self, token_hash: str, session: Session) -> None:
        with self._transaction() as db:
            db.execute(
                "INSERT INTO sessions (token_hash, reader, csrf, name, created_at)"
                " VALUES (?, ?, ?, ?, ?)",
                (token_hash, session.reader, session.csrf, session.name, time.time()),
            )

    def session(self, token_hash: str) -> Session | None:
        with self._lock:
            row = self._db.execute(
                "SELECT reader, csrf, name FROM sessions WHERE token_hash = ?", (token_hash,)
            ).fetchone()
        return Session(row["reader"], row["csrf"], row["name"]) if row is not None else None

    # --- requests -----------------------------------------------------------------------
    def add_request(
        self,
        reader: str,
        *,
        shelf: str,
        board: int,
        position_m: float,
        book_id: str | None = None,
        title: str = "",
        view: int | None = None,
        column_px: float | None = None,
        max_open: int | None = None,
    ) -> Request | None:
        """A new queued request; None when the reader already holds ``max_open`` open ones."""
        with self._transaction() as db:
            if max_open is not None and self._open_count(db, reader) >= max_open:
                return None
            cursor = db.execute(
                "INSERT INTO requests (reader, book_id, title, shelf, board, view, column_px,"
                " position_m, state, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'queued', ?)",
                (reader, book_id, title, shelf, board, view, column_px, position_m, time.time()),
            )
            request_id = int(cursor.lastrowid or 0)
        found = self.request(request_id)
        assert found is not None
        return found

    @staticmethod
    def _open_count(db: sqlite3.Connection, reader: str) -> int:
        row = db.execute(
            "SELECT COUNT(*) FROM requests WHERE reader = ? AND state IN ('queued', 'running')",
            (reader,),
        ).fetchone()
        return int(row[0])

    def open_count(self, reader: str) -> int:
        with self._lock:
            return self._open_count(self._db, reader)

    def request(self, request_id: int) -> Request | None:
        with self._lock:
            row = self._db.execute("SELECT * FROM requests WHERE id = ?", (request_id,)).fetchone()
        return _request(row) if row is not None else None

    def requests(self, *, limit: int = 200) -> list[Request]:
        """The open requests (queue order) then the latest ended ones, up to ``limit``."""
        with self._lock:
            open_rows = self._db.execute(
                "SELECT * FROM requests WHERE state IN ('queued', 'running') ORDER BY id"
            ).fetchall()
            ended = self._db.execute(
                "SELECT * FROM requests WHERE state NOT IN ('queued', 'running')"
                " ORDER BY id DESC LIMIT ?",
                (max(0, limit - len(open_rows)),),
            ).fetchall()
        return [_request(row) for row in open_rows] + [_request(row) for row in ended]

    def next_queued(self) -> Request | None:
        with self._lock:
            row = self._db.execute(
                "SELECT * FROM requests WHERE state = 'queued' ORDER BY id LIMIT 1"
            ).fetchone()
        return _request(row) if row is not None else None

    def queue_positions(self) -> dict[int, int]:
        """Queued request id -> its place in the queue (1 = next)."""
        with self._lock:
            rows = self._db.execute(
                "SELECT id FROM requests WHERE state = 'queued' ORDER BY id"
            ).fetchall()
        return {int(row["id"]): i + 1 for i, row in enumerate(rows)}

    def mark_running(self, request_id: int) -> bool:
        """queued -> running; False when it is no longer queued (cancelled meanwhile)."""
        with self._transaction() as db:
            cursor = db.execute(
                "UPDATE requests SET state = 'running', started_at = ?"
                " WHERE id = ? AND state = 'queued'",
                (time.time(), request_id),
            )
        return cursor.rowcount == 1

    def requeue(self, request_id: int) -> None:
        """running -> queued, for a request the robot refused before starting anything."""
        with self._transaction() as db:
            db.execute(
                "UPDATE requests SET state = 'queued', started_at = NULL"
                " WHERE id = ? AND state = 'running'",
                (request_id,),
            )

    def cancel_queued(self, request_id: int, reason: str, state: str = "cancelled") -> bool:
        """queued -> cancelled (or ``state``, an end state); False when it is not queued."""
        if state not in END_STATES:
            raise ValueError(f"not an end state: {state}")
        with self._transaction() as db:
            cursor = db.execute(
                "UPDATE requests SET state = ?, reason = ?, finished_at = ?"
                " WHERE id = ? AND state = 'queued'",
                (state, reason, time.time(), request_id),
            )
        return cursor.rowcount == 1

    def finish(
        self,
        request_id: int,
        state: str,
        *,
        reason: str = "",
        attempts: int = 0,
        duration_clock_s: float | None = None,
        duration_wall_s: float | None = None,
    ) -> bool:
        """An open request ends as ``state``; False when it had ended already."""
        if state not in END_STATES:
            raise ValueError(f"not an end state: {state}")
        with self._transaction() as db:
            cursor = db.execute(
                "UPDATE requests SET state = ?, reason = ?, attempts = ?, finished_at = ?,"
                " duration_clock_s = ?, duration_wall_s = ?"
                " WHERE id = ? AND state IN ('queued', 'running')",
                (
                    state,
                    reason,
                    attempts,
                    time.time(),
                    duration_clock_s,
                    duration_wall_s,
                    request_id,
                ),
            )
        return cursor.rowcount == 1


def _escape_like(text: str) -> str:
    return text.replace("\\", "\\\\").replace("%", "\\%").replace("_", "\\_")


def _entry(row: sqlite3.Row) -> CatalogueEntry:
    return CatalogueEntry(
        id=row["id"],
        title=row["title"],
        author=row["author"],
        call_number=row["call_number"],
        shelf=row["shelf"],
        board=int(row["board"]),
        position_m=float(row["position_m"]),
    )


def _request(row: sqlite3.Row) -> Request:
    return Request(**{key: row[key] for key in row.keys()})  # noqa: SIM118  # a Row's keys
