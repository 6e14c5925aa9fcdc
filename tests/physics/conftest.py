"""Shared fixtures of the physics world's tests: one settled world per seed, built once."""

from __future__ import annotations

from typing import Any

import pytest

from bookbot_bt.config import load_config
from bookbot_bt.drivers.sim.build import build_world

pytest.importorskip("mujoco")


def physics_world(seed: int = 0, **sim: Any) -> Any:
    """A fresh physics world of the shipped config (settled, at time 0)."""
    return build_world(load_config(None).with_sim(seed=seed, world="physics", **sim))


@pytest.fixture(scope="module")
def world0() -> Any:
    return physics_world(0)
