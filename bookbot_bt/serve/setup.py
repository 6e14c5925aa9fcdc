"""Putting the service together: config, store, robot worker, catalogue, app.

Shared by `bookbot serve`, the benchmark and the tests, so that all three run the same
service.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bookbot_bt.config import RobotConfig, load_config
from bookbot_bt.errors import BookbotError
from bookbot_bt.library import LibraryMap
from bookbot_bt.serve.auth import operator_token
from bookbot_bt.serve.remote import ProcessLink
from bookbot_bt.serve.service import Service, ServiceOptions
from bookbot_bt.serve.store import Store
from bookbot_bt.serve.worker import RobotWorker, WorkerOptions


def robot_config(config_path: str | Path | None, seed: int | None = None) -> RobotConfig:
    config = load_config(config_path)
    return config.with_sim(seed=seed) if seed is not None else config


def open_store(db: str | Path) -> Store:
    """The SQLite store at ``db``.

    Raises:
        BookbotError: the file cannot be opened as a database.
    """
    import sqlite3

    try:
        return Store(db)
    except sqlite3.Error as error:
        raise BookbotError(f"--db {db}: cannot open it as an SQLite database: {error}") from error


def open_service(
    *,
    db: str | Path,
    config_path: str | Path | None = None,
    fast: bool = False,
    token_file: str | Path | None = None,
    seed: int | None = None,
    rate_hz: float = 20.0,
    token: str | None = None,
    options: ServiceOptions | None = None,
    robot_process: bool = False,
) -> tuple[Service, str, Any]:
    """A started service over a started robot worker, its operator token and its app.

    On the simulation the catalogue of the simulated library replaces the store's (the
    seed may have changed since the last start); a real library imports its own
    (`bookbot catalogue import`). ``robot_process`` runs the robot worker in a process of
    its own (`ProcessLink`), else in a thread of this one.

    Raises:
        BookbotError: a bad config, database, token file, or devices that do not open.
    """
    from bookbot_bt.serve.app import create_app

    config = robot_config(config_path, seed)
    library = LibraryMap.load(config.library_path)
    token = token or operator_token(token_file)
    store = open_store(db)
    worker_options = WorkerOptions(fast=fast, rate_hz=rate_hz)
    worker: RobotWorker | ProcessLink
    if robot_process:
        worker = ProcessLink(config, worker_options)
    else:
        worker = RobotWorker(config, worker_options)
    try:
        worker.start()
    except BaseException:
        store.close()
        raise
    entries = worker.catalogue()
    if entries:
        store.replace_catalogue(entries, prune=True)  # the simulated library, as it is now
    service = Service(store, worker, library, options)
    service.start()
    return service, token, create_app(service, token)
