"""A tree run of the worker: why it failed names the skill that failed, not the retry."""

from __future__ import annotations

from bookbot_bt.clock import SimClock
from bookbot_bt.config import load_config
from bookbot_bt.serve.execution import FAILURE, TreeRun

TREE = {
    "tree": "two_tries",
    "root": {
        "retry": {
            "name": "Twice",
            "attempts": 2,
            "child": {"locate_spine": {"name": "Find the book", "by": "index", "book": 0}},
        }
    },
}


def test_the_reason_names_the_skill_that_failed_not_the_retry() -> None:
    clock = SimClock()
    run = TreeRun(TREE, {}, drivers=None, clock=clock, robot=None, config=load_config(None))
    status = run.tick()
    while status not in (FAILURE,) and run.ticks < 20:
        clock.advance(0.05)
        status = run.tick()
    assert status == FAILURE
    assert run.failure_reason() == "Find the book: no books on the blackboard (scan_shelf first)"
    nodes = {node.name: node for node in run.nodes()}
    assert nodes["Twice"].kind == "retry" and nodes["Find the book"].parent == nodes["Twice"].id
    run.close()
    assert run.finished
