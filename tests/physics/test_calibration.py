"""The physics world carries the same calibration errors as the geometric one (the hard
suite's camera, joint and shelf offsets), drawn from the same seed."""

from __future__ import annotations

from typing import Any

import numpy as np

from bookbot_bt.config import load_config
from bookbot_bt.drivers.sim.build import build_world
from tests.physics.conftest import physics_world

ERRORS = {
    "camera_offset_mm": 1.0,
    "camera_rot_deg": 0.3,
    "joint_offset_deg": 0.2,
    "shelf_offset_mm": 5.0,
}


def test_the_errors_match_the_geometric_worlds_and_the_robot_is_told_the_map() -> None:
    physics = physics_world(3, **ERRORS)
    geometric: Any = build_world(load_config(None).with_sim(seed=3, world="geometric", **ERRORS))
    np.testing.assert_allclose(physics.joint_offsets, geometric.joint_offsets)
    assert np.any(physics.joint_offsets != 0.0)
    np.testing.assert_allclose(physics.hand_model.camera_error, geometric.hand_model.camera_error)
    assert not np.allclose(physics.hand_model.camera_error, np.eye(4))
    for shelf_id, shelf in physics.library.shelves.items():
        assert shelf.pose == geometric.library.shelves[shelf_id].pose
        mapped = physics.map.shelves[shelf_id].pose
        moved_m = np.hypot(shelf.pose.x - mapped.x, shelf.pose.y - mapped.y)
        assert 0.0 < moved_m <= 5e-3 * np.sqrt(2) + 1e-12


def test_the_encoders_read_the_true_angles_less_the_joint_offsets() -> None:
    world = physics_world(3, joint_offset_deg=0.2, waver_mm=0.0)
    world.step_to(0.2)
    read = np.asarray(world.arm.joint_positions())
    true = world.arm_qpos()
    np.testing.assert_allclose(true - read, world.arm.offsets, atol=1e-12)
    # with the waver off, what is left is the calibration error
    np.testing.assert_allclose(world.arm.offsets, world.joint_offsets, atol=1e-9)


def test_without_errors_the_shelves_stand_on_the_map() -> None:
    world = physics_world(3)
    for shelf_id, shelf in world.library.shelves.items():
        assert shelf.pose == world.map.shelves[shelf_id].pose
    assert not np.any(world.joint_offsets)
