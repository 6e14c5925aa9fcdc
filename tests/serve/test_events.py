"""The live channel (Server-Sent Events) through a real server on 127.0.0.1."""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Iterator
from typing import Any

import httpx
import pytest
import uvicorn

from tests.serve.conftest import Api
from tests.serve.fakes import shelf_view


@pytest.fixture
def base_url(api: Api) -> Iterator[str]:
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(api.app, log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not server.started:
        thread.join(0.01)
    yield f"http://127.0.0.1:{sock.getsockname()[1]}"
    server.should_exit = True
    thread.join(10)
    sock.close()


def _events(lines: Iterator[str]) -> Iterator[tuple[str, dict[str, Any]]]:
    kind = ""
    for line in lines:
        if line.startswith("event: "):
            kind = line[len("event: ") :]
        elif line.startswith("data: "):
            yield kind, json.loads(line[len("data: ") :])


def test_the_stream_sends_the_state_then_every_change_to_each_reader(
    api: Api, base_url: str
) -> None:
    with (
        httpx.Client(base_url=base_url, timeout=10) as reader,
        httpx.Client(base_url=base_url, timeout=10) as other,
    ):
        csrf = reader.post("/api/session").json()["csrf"]
        other.post("/api/session")
        with (
            reader.stream("GET", "/api/events") as mine,
            other.stream("GET", "/api/events") as theirs,
        ):
            assert mine.headers["content-type"].startswith("text/event-stream")
            events = _events(mine.iter_lines())
            seen = _events(theirs.iter_lines())
            kind, robot = next(events)
            assert kind == "robot" and robot["state"] == "idle" and robot["nodes"]
            assert next(seen)[0] == "robot"
            made = reader.post(
                "/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf}
            ).json()
            states = []
            for kind, data in events:
                if kind == "request" and data["id"] == made["id"]:
                    assert data["mine"] is True and data["reader"]
                    states.append(data["state"])
                if "running" in states:
                    break
            for kind, data in seen:
                if kind == "request" and data["id"] == made["id"]:
                    assert data["mine"] is False and data["reader"] is None
                    break
            api.robot.show(shelf_view(view_id=9))
            api.robot.finish("delivered")
            kinds = set()
            for kind, data in events:
                kinds.add(kind)
                if kind == "view":
                    assert data["view"] == 9 and data["books"][0]["title_guess"]
                if kind == "request" and data["state"] == "delivered":
                    break
            assert {"view", "robot"} <= kinds
