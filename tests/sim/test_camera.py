"""The simulated camera: frames from the camera's pose, the same for the same seed, and
the books' true poses given back by perception within its targets."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import Frame, Pose2D
from bookbot_bt.drivers.sim import SimWorld
from bookbot_bt.drivers.sim.geometry import invert
from bookbot_bt.kinematics.scan import plan_scan_pose
from bookbot_bt.perception import locate_books
from bookbot_bt.perception.render import ground_truth
from tests.sim.conftest import WorldFactory

VIEWS = (("A1", 0), ("B2", 1), ("C1", 0))


def _scan(world: SimWorld, shelf_id: str, board: int) -> tuple[Frame, Frame]:
    T = world.library.T_world_shelf(shelf_id, board)
    pose = plan_scan_pose(world.robot, T)
    world.place_robot(Pose2D(*pose.base), pose.arm)
    world.laser.set(True)
    on = world.camera.capture()
    world.laser.set(False)
    off = world.camera.capture()
    return on, off


def test_frames_show_the_stripe_only_with_the_laser_on(make_world: WorldFactory) -> None:
    world = make_world(seed=3, waver_mm=0.0)
    on, off = _scan(world, "A1", 0)
    assert on.laser_on and not off.laser_on
    assert on.image.shape == (440, 512) and on.image.dtype == np.uint8
    assert not on.image.flags.writeable
    assert np.count_nonzero(on.image > 200) > 20 * np.count_nonzero(off.image > 200) + 500
    assert on.stamp_s == world.now_s


def test_same_seed_same_frames(make_world: WorldFactory) -> None:
    frames = [_scan(make_world(seed=5), "B2", 1) for _ in range(2)]
    assert np.array_equal(frames[0][0].image, frames[1][0].image)
    assert np.array_equal(frames[0][1].image, frames[1][1].image)
    other = _scan(make_world(seed=6), "B2", 1)
    assert not np.array_equal(frames[0][0].image, other[0].image)


def test_a_camera_facing_the_aisle_sees_nothing(make_world: WorldFactory) -> None:
    world = make_world()
    frame = world.camera.capture()
    assert frame.image.mean() < 30


def test_perception_gives_the_true_poses_back(make_world: WorldFactory) -> None:
    world = make_world(seed=3, waver_mm=0.0)
    boundary_errors: list[float] = []
    lean_errors: list[float] = []
    wanted = found = 0
    for shelf_id, board in VIEWS:
        on, off = _scan(world, shelf_id, board)
        books = [
            b for b in locate_books(on.image, world.sensor, scene_image=off.image) if not b.partial
        ]
        shelf = world.library.shelf(shelf_id)
        T_shelf_camera = invert(shelf.T_world_shelf(board)) @ world.hand()["camera"]
        truths = ground_truth(world.camera.scene(shelf, board), T_shelf_camera, world.sensor)
        for truth in truths:
            if truth.partial:
                continue
            wanted += 1
            centre = 0.5 * (truth.y_left + truth.y_right)
            match = [b for b in books if abs(b.y_center - centre) < truth.thickness / 2]
            if not match:
                continue
            found += 1
            book = match[0]
            if truth.left_visible:
                boundary_errors.append(abs(book.y_left - truth.y_left))
            if truth.right_visible:
                boundary_errors.append(abs(book.y_right - truth.y_right))
            lean_errors.append(abs(book.lean - truth.lean))
    assert wanted >= 10
    assert found >= wanted - 1
    errors_mm = np.array(boundary_errors) * 1e3
    assert np.median(errors_mm) <= 0.5
    assert np.percentile(errors_mm, 95) <= 1.5
    assert np.degrees(np.median(lean_errors)) <= 0.5
    assert np.degrees(np.max(lean_errors)) == pytest.approx(0.0, abs=2.5)
