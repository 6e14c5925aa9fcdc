"""`bookbot serve` killed and started again: nothing lost, the running request interrupted."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest

from tests.serve.waiting import wait_until


@contextmanager
def serving(db: Path, *extra: str) -> Iterator[tuple[subprocess.Popen[str], str]]:
    """A `bookbot serve` process on a free port, and its base URL."""
    command = [sys.executable, "-m", "bookbot_bt.cli", "serve", "--port", "0", "--db", str(db)]
    process = subprocess.Popen(
        [*command, *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert process.stdout is not None and process.stderr is not None
        first = process.stdout.readline()
        assert first.startswith("bookbot serve: http://"), first + process.stderr.read()
        url = first.split()[2].rstrip("/")
        yield process, url
    finally:
        if process.poll() is None:
            process.kill()
        process.wait(30)
        for stream in (process.stdout, process.stderr):
            if stream is not None:
                stream.close()


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie waiting to be reaped does not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def _state(client: httpx.Client, request_id: int) -> str:
    state: str = client.get(f"/api/requests/{request_id}").json()["state"]
    return state


@pytest.mark.slow
def test_a_killed_server_loses_nothing_and_the_running_request_comes_back_interrupted(
    tmp_path: Path,
) -> None:
    db = tmp_path / "serve.db"
    cookies = httpx.Cookies()
    with serving(db) as (process, url):  # real time: the first request runs for a while
        with httpx.Client(base_url=url, cookies=cookies, timeout=20) as client:
            session = client.post("/api/session").json()
            headers = {"X-CSRF-Token": session["csrf"]}
            first = client.post("/api/requests", json={"book_id": "B1-1-05"}, headers=headers)
            second = client.post("/api/requests", json={"book_id": "B1-1-06"}, headers=headers)
            assert (first.status_code, second.status_code) == (201, 201)
            ids = (first.json()["id"], second.json()["id"])
            wait_until(lambda: _state(client, ids[0]) == "running", 30, "the first to run")
            cookies.update(client.cookies)
        robots = _children(process.pid)
        assert robots, "the robot runs in a process of its own"
        os.kill(process.pid, signal.SIGKILL)
        process.wait(30)
        # The robot's process notices its parent is gone, stops the robot and ends.
        wait_until(lambda: not any(_alive(pid) for pid in robots), 30, "the robot to stop")
    with serving(db, "--fast") as (process, url):
        with httpx.Client(base_url=url, cookies=cookies, timeout=20) as client:
            before = client.get(f"/api/requests/{ids[0]}").json()
            assert (before["state"], before["reason"]) == ("failed", "interrupted")
            assert before["mine"] is True  # the session survived the restart too
            after = client.get(f"/api/requests/{ids[1]}").json()
            assert after["state"] in ("queued", "running", "delivered") and after["mine"]
            wait_until(lambda: _state(client, ids[1]) not in ("queued", "running"), 120)
            assert _state(client, ids[0]) == "failed"  # never silently retried
            items = client.get("/api/requests").json()["items"]
            assert sorted(item["id"] for item in items) == sorted(ids)
        started = time.monotonic()
        process.send_signal(signal.SIGINT)
        assert process.wait(30) == 130
        assert time.monotonic() - started < 15
