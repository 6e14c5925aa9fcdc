"""The simulated camera delivers frames asynchronously: a request returns at once with a
snapshot of the world taken then, the frame is rendered in the camera's thread, and the
run repeats for a seed whether or not requests are cancelled."""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.drivers.sim import SimWorld
from bookbot_bt.drivers.sim.camera import SimCamera, Snapshot
from bookbot_bt.kinematics.scan import plan_scan_pose
from tests.sim.conftest import WorldFactory


def _face(world: SimWorld, shelf_id: str = "A1", board: int = 0) -> None:
    pose = plan_scan_pose(world.robot, world.library.T_world_shelf(shelf_id, board))
    world.place_robot(Pose2D(*pose.base), pose.arm)


def test_a_request_returns_before_the_render_and_shows_the_world_at_that_instant(
    make_world: WorldFactory, monkeypatch: pytest.MonkeyPatch
) -> None:
    world = make_world(seed=3, waver_mm=0.0)
    _face(world)
    gate, shots = threading.Event(), []
    render = SimCamera.render_snapshot

    def slow(self: SimCamera, shot: Snapshot) -> Any:
        shots.append(shot)
        assert gate.wait(10.0), "the test never opened the gate"
        return render(self, shot)

    monkeypatch.setattr(SimCamera, "render_snapshot", slow)
    world.laser.set(True)
    request = world.camera.request()  # returns although the render cannot finish yet
    assert not request.done() and request.due_s == world.now_s
    book = next(b for b, _ in _snapshot_books(world))
    before = book.T_shelf_book.copy()
    book.T_shelf_book = before.copy()
    book.T_shelf_book[1, 3] += 0.05  # the world moves on after the exposure
    world.laser.set(False)
    gate.set()
    frame = request.result(10.0)
    assert frame.laser_on and frame.stamp_s == world.now_s
    (shot,) = shots
    pose = next(T for b, T in shot.books if b is book)
    assert np.array_equal(pose, before)  # the snapshot's pose, not the moved one


def _snapshot_books(world: SimWorld) -> tuple[Any, ...]:
    _, T_world_camera = world.camera_pose_at(world.now_s)
    return world.camera.snapshot(T_world_camera).books


def test_a_cancelled_request_keeps_the_frames_after_it_the_same(
    make_world: WorldFactory,
) -> None:
    frames = []
    for cancel in (False, True):
        world = make_world(seed=5)
        _face(world, "B2", 1)
        world.laser.set(True)
        first = world.camera.request()
        if cancel:
            first.cancel()
        world.laser.set(False)
        frames.append(world.camera.request().result(10.0))
        assert first.cancelled() == cancel
        world.camera.close()
    assert np.array_equal(frames[0].image, frames[1].image)
