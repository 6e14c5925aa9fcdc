"""What the robot is told and what is true differ as the suites say: calibration errors,
rotational wavering, sensing latency and the randomised look of the frames."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from bookbot_bt.drivers.interfaces import Pose2D
from bookbot_bt.kinematics.scan import plan_scan_pose
from tests.sim.conftest import WorldFactory, run


def _camera_rotation_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(float(np.linalg.norm(pin.log3(a[:3, :3].T @ b[:3, :3]))))


def test_the_camera_and_the_joints_are_off_by_at_most_their_settings(
    make_world: WorldFactory,
) -> None:
    nominal = make_world(seed=4, waver_mm=0.0)
    wrong = make_world(seed=4, waver_mm=0.0, camera_offset_mm=1.0, camera_rot_deg=0.3)
    error = wrong.hand_model.camera_error
    assert error is not None
    assert 0.0 < np.linalg.norm(error[:3, 3]) <= 0.001 + 1e-12
    assert 0.0 < _camera_rotation_deg(np.eye(4), error) <= 0.3 + 1e-9
    T0, T1 = nominal.hand()["camera"], wrong.hand()["camera"]
    assert 0.0 < np.linalg.norm(T0[:3, 3] - T1[:3, 3]) <= 0.001 + 1e-9
    np.testing.assert_allclose(nominal.hand()["gripper"], wrong.hand()["gripper"])
    joints = make_world(seed=4, waver_mm=0.0, joint_offset_deg=0.2)
    offsets = np.degrees(joints.joint_offsets)
    assert np.all(np.abs(offsets) <= 0.2) and np.any(offsets != 0)
    # the encoders read the same angles; the hand is elsewhere
    np.testing.assert_allclose(joints.arm.joint_positions(), nominal.arm.joint_positions())
    assert np.linalg.norm(joints.hand()["gripper"][:3, 3] - nominal.hand()["gripper"][:3, 3]) > 0


def test_every_shelf_stands_up_to_its_offset_off_the_map(make_world: WorldFactory) -> None:
    world = make_world(seed=5, shelf_offset_mm=5.0)
    for shelf_id, mapped in world.map.shelves.items():
        true = world.library.shelf(shelf_id)
        assert (
            abs(true.pose.x - mapped.pose.x) <= 0.005 and abs(true.pose.y - mapped.pose.y) <= 0.005
        )
        assert true.pose != mapped.pose
        end = mapped.length_m / 2 * abs(true.pose.yaw - mapped.pose.yaw)
        assert end <= 0.0025 + 1e-9
    book = world.board_books("A1", 1)[0]
    np.testing.assert_allclose(
        book.T_world_book, world.library.shelf("A1").T_world_shelf(1) @ book.T_shelf_book
    )


def test_the_hand_turns_as_it_wavers_when_asked(make_world: WorldFactory) -> None:
    still = make_world(seed=1, waver_mm=0.0)
    turning = make_world(seed=1, waver_mm=0.0, waver_rot_deg=0.5)
    angles = []
    for t in np.linspace(0.0, 10.0, 40):
        run(still, 0.25)
        run(turning, 0.25)
        angles.append(_camera_rotation_deg(still.hand()["camera"], turning.hand()["camera"]))
        assert t >= 0
    assert 0.1 < max(angles) <= 1.0
    assert max(angles) - min(angles) > 0.05


def test_a_frame_shows_the_world_of_its_latency_ago(make_world: WorldFactory) -> None:
    world = make_world(seed=1, latency_ms=60.0)
    stand = world.library.stand_pose("B1")
    world.place_robot(Pose2D(stand.x, stand.y, stand.yaw))
    run(world, 0.5)
    frame = world.camera.capture()
    assert frame.stamp_s == np.float64(frame.stamp_s)
    # the pose of the last world step at or before the latency (steps are 5 to 50 ms)
    assert world.now_s - 0.06 - 0.05 - 1e-9 <= frame.stamp_s <= world.now_s - 0.06 + 1e-9


def test_randomised_frames_are_seeded_and_differ_from_the_plain_look(
    make_world: WorldFactory,
) -> None:
    frames = []
    for variation in (False, True, True):
        world = make_world(seed=2, waver_mm=0.0, render_variation=variation, image_noise=0.0)
        pose = plan_scan_pose(world.robot, world.library.T_world_shelf("B1", 1))
        world.place_robot(Pose2D(*pose.base), pose.arm)
        frames.append(world.camera.render_pair(world.hand()["camera"])[1].astype(np.int16))
    plain, varied, again = frames
    assert np.abs(plain - varied).mean() > 1.0
    assert np.abs(varied - again).mean() < 3.0
