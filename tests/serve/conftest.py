"""Fixtures of the service tests: the app over a stand-in robot, and readers' clients."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from bookbot_bt.library import LibraryMap
from bookbot_bt.library.catalogue import CatalogueEntry
from bookbot_bt.serve.app import create_app
from bookbot_bt.serve.service import Service
from bookbot_bt.serve.store import Store
from tests.serve.fakes import FakeRobot

TOKEN = "operator-token-for-tests-0123456789"

BOOKS = (
    CatalogueEntry("B1-1-00", "The Silent River", "Ada Berg", "QA76.10 .B12 1999", "B1", 1, 0.1),
    CatalogueEntry(
        "B1-1-01", "A History of Optics", "Alan Sato", "QA77.20 .S34 2001", "B1", 1, 0.0
    ),
    CatalogueEntry("A2-0-03", "Ünïcode Ärchive", "Olga Weber", "PR11.5 .W1 1960", "A2", 0, -0.2),
    CatalogueEntry("A2-0-04", "100% Pure_Salt", "Rosa Rossi", "PR12.5 .R1 1961", "A2", 0, -0.25),
)


@dataclass
class Api:
    """The app, its service, the stand-in robot and a way to make readers."""

    app: Any
    service: Service
    robot: FakeRobot
    reader: Callable[[], tuple[TestClient, str]]
    operator: dict[str, str]


@pytest.fixture
def api(tmp_path: Path) -> Iterator[Api]:
    store = Store(tmp_path / "serve.db")
    store.replace_catalogue(BOOKS)
    robot = FakeRobot()
    service = Service(store, robot, LibraryMap.load())
    service.start()
    app = create_app(service, TOKEN)
    clients: list[TestClient] = []

    def reader() -> tuple[TestClient, str]:
        client = TestClient(app)
        clients.append(client)
        answer = client.post("/api/session")
        assert answer.status_code == 200
        return client, answer.json()["csrf"]

    yield Api(app, service, robot, reader, {"Authorization": f"Bearer {TOKEN}"})
    for client in clients:
        client.close()
    service.stop()
    store.close()
