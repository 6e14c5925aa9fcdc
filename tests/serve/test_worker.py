"""The robot worker on the simulated robot: a delivery, a halt within one tick, a cancel."""

from __future__ import annotations

import queue
from collections.abc import Iterator
from typing import Any

import cv2
import numpy as np
import pytest

from bookbot_bt.config import load_config
from bookbot_bt.serve.link import Job, JobUpdate, LinkEvent, RobotState, ShelfView, Target
from bookbot_bt.serve.simcatalogue import sim_catalogue
from bookbot_bt.serve.worker import RobotWorker, WorkerOptions
from tests.serve.waiting import wait_until

#: A book of the default world (seed 0) away from the board's ends.
TARGET_ID = "B1-1-05"


@pytest.fixture
def worker() -> Iterator[RobotWorker]:
    robot = RobotWorker(load_config(None), WorkerOptions(fast=True))
    robot.start()
    yield robot
    robot.close()


def _target(book_id: str = TARGET_ID) -> Target:
    entry = next(e for e in sim_catalogue(load_config(None)) if e.id == book_id)
    return Target(entry.shelf, entry.board, entry.position_m)


def _updates(events: queue.Queue[LinkEvent]) -> Iterator[JobUpdate]:
    while True:
        event = events.get(timeout=120)
        if isinstance(event, JobUpdate):
            yield event


@pytest.mark.slow
def test_a_job_brings_the_right_book_to_the_desk_and_hands_it_over(worker: RobotWorker) -> None:
    events: queue.Queue[LinkEvent] = queue.Queue()
    judged: dict[str, Any] = {}
    world: Any = worker.drivers.world

    def listen(event: LinkEvent) -> None:
        if isinstance(event, JobUpdate) and event.phase == "delivered":
            truth = world.truth()  # on the worker's thread, at the moment of delivery
            judged["held"] = [book.id for book in truth.in_gripper]
            judged["desk_m"] = truth.base_pose.distance_to(world.library.home)
        events.put(event)

    worker.subscribe(listen)
    assert worker.submit(Job(7, _target()))
    assert not worker.submit(Job(8, _target()))  # one job at a time
    updates = _updates(events)
    assert next(updates).phase == "running"
    done = next(updates)
    assert (done.request_id, done.phase, done.reason) == (7, "delivered", "")
    # Both durations are reported: the robot's clock (a fetch drives there and back, tens of
    # simulated seconds) and the wall's (which, on a loaded machine, may be the longer).
    assert done.attempts >= 1 and done.duration_clock_s > 10 and done.duration_wall_s > 0
    assert judged["held"] == [TARGET_ID] and judged["desk_m"] < 0.2
    wait_until(lambda: worker.state().mode == "idle", 60, "the hand-over")
    assert worker.state().tree == "hand_over"
    assert world.truth().in_gripper == ()
    view = worker.latest_view()
    assert isinstance(view, ShelfView) and (view.shelf, view.board) == ("B1", 1)
    image = cv2.imdecode(np.frombuffer(view.png, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None and image.shape[:2] == (view.height_px, view.width_px)
    assert len(view.books) >= 3
    # The target is among the books outlined, where the catalogue put it.
    target = _target()
    assert any(abs(b.position_m - target.position_m) < 0.01 for b in view.books)


def test_a_halt_stops_the_tree_within_one_tick_and_every_terminate_runs(
    worker: RobotWorker,
) -> None:
    seen: list[RobotState] = []
    updates: list[JobUpdate] = []
    worker.subscribe(
        lambda e: seen.append(e) if isinstance(e, RobotState) else updates.append(e)  # type: ignore[arg-type]
    )
    assert worker.submit(Job(1, _target()))

    def driving() -> bool:
        nodes = {node.name: node.status for node in worker.state().nodes}
        return nodes.get("Drive to shelf") == "RUNNING" and worker.state().ticks > 5

    wait_until(driving, 60, "the base to drive")
    worker.halt("test halt")
    # Read right after the command is queued: the worker may tick between a reading taken
    # before the call and the call itself when the machine is loaded, but never more than
    # once after the command is in the queue (commands are taken between ticks).
    ticks_at_halt = worker.state().ticks
    wait_until(lambda: worker.state().mode == "halted", 10, "halted")
    state = worker.state()
    assert state.ticks - ticks_at_halt <= 1
    assert all(node.status != "RUNNING" for node in state.nodes)
    assert worker.drivers.base.velocity() == (0.0, 0.0)
    failed = [u for u in updates if u.phase == "failed"]
    assert [u.request_id for u in failed] == [1] and "test halt" in failed[0].reason
    assert not worker.submit(Job(2, _target()))  # refused while halted
    worker.resume()
    wait_until(lambda: worker.state().mode == "idle", 10, "idle after resume")
    assert worker.submit(Job(3, _target()))
    wait_until(lambda: worker.cancel(3), 10, "the job to start")
    wait_until(lambda: any(u.phase == "cancelled" for u in updates), 10, "the cancel")
    assert worker.state().mode == "idle"
