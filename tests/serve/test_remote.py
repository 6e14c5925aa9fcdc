"""The robot worker in a process of its own (`ProcessLink`), behind the same interface."""

from __future__ import annotations

import queue

import pytest

from bookbot_bt.config import load_config
from bookbot_bt.errors import BookbotError
from bookbot_bt.serve.link import Job, JobUpdate, LinkEvent, RobotState, ShelfView, Target
from bookbot_bt.serve.remote import ProcessLink
from bookbot_bt.serve.worker import WorkerOptions
from tests.serve.waiting import wait_until


@pytest.mark.slow
def test_jobs_states_and_views_cross_the_process_boundary() -> None:
    link = ProcessLink(load_config(None), WorkerOptions(fast=True))
    link.start()
    try:
        events: queue.Queue[LinkEvent] = queue.Queue()
        link.subscribe(events.put)
        entry = next(e for e in link.catalogue() if e.id == "B1-1-05")
        assert link.submit(Job(1, Target(entry.shelf, entry.board, entry.position_m)))
        assert not link.submit(Job(2, Target("B1", 1, 0.0)))  # busy
        seen: list[str] = []
        while link.latest_view() is None:  # the scan's view comes back through the queue
            event = events.get(timeout=120)
            if isinstance(event, JobUpdate):
                seen.append(event.phase)
        view = link.latest_view()
        assert isinstance(view, ShelfView) and view.png.startswith(b"\x89PNG")
        assert seen == ["running"] and link.state().request_id == 1
        assert any(node.status == "RUNNING" for node in link.state().nodes)
        assert link.cancel(1)
        wait_until(lambda: link.state().mode == "idle", 30, "the cancel")
        while "cancelled" not in seen:
            event = events.get(timeout=30)
            if isinstance(event, JobUpdate):
                seen.append(event.phase)
        link.halt("test")
        wait_until(lambda: link.state().mode == "halted", 10, "halted")
        assert isinstance(link.state(), RobotState) and link.state().reason == "test"
        assert not link.submit(Job(4, Target("B1", 1, 0.0)))
        link.resume()
        wait_until(lambda: link.state().mode == "idle", 10, "idle")
    finally:
        link.close()
    assert not link._process.is_alive()


def test_a_robot_that_cannot_start_is_reported(tmp_path: object) -> None:
    config = load_config(None)
    broken = type(config)(
        **{**config.__dict__, "library_path": config.library_path.with_name("nope.yaml")}
    )
    link = ProcessLink(broken, WorkerOptions(fast=True))
    with pytest.raises(BookbotError, match=r"nope\.yaml"):
        link.start()
