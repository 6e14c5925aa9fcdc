"""Every shipped tree runs on both worlds: skills and trees cannot tell which one they are on.

A run may fail as a tree (the physics world decides differently from the geometric rules:
a book slips, a motion stalls), but it must end as a tree ends: success or a skill's
failure, never an exception from a driver, a malformed reading or a hang.
"""

from __future__ import annotations

import re
from typing import Any

import pytest

from bookbot_bt.config import load_config
from bookbot_bt.loader.search import project_trees_dir
from bookbot_bt.runner import RunOptions, run_tree

pytestmark = pytest.mark.slow

TREES = sorted(p.stem for p in project_trees_dir().glob("*.yaml"))
SEED = 1


@pytest.mark.parametrize("world", ["geometric", "physics"])
@pytest.mark.parametrize("tree", TREES)
def test_every_shipped_tree_runs_on_both_worlds(tree: str, world: str) -> None:
    if world == "geometric" and tree in ("fetch_book", "fetch_and_return", "scan_shelf"):
        pytest.skip("run on the geometric world by tests/trees already")
    config = load_config(None).with_sim(seed=SEED, world=world)
    seen: dict[str, Any] = {}

    def on_finish(drivers: Any, blackboard: Any) -> None:
        seen["kind"] = type(drivers.world).__name__
        seen["truth"] = drivers.world.truth()

    result = run_tree(
        tree, {}, RunOptions(config=config, display="quiet", on_finish=on_finish, timeout_s=300)
    )
    assert result.exit_code in (0, 1), result.reason
    assert not re.match(r"[A-Z]\w*(Error|Exception)\b", result.reason), result.reason
    if tree == "demo":
        return  # builtin skills only: no robot, no world
    assert seen["kind"] == ("PhysicsWorld" if world == "physics" else "SimWorld")
    if tree in ("fetch_book", "scan_shelf", "carry_to_desk"):
        assert result.exit_code == 0, result.reason
    if tree == "fetch_book":
        held = seen["truth"].in_gripper
        target = result.blackboard["/target/book"]
        assert len(held) == 1 and abs(held[0].thickness_m - target.thickness_m) < 0.003
