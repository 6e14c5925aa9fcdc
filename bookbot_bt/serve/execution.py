"""One tree run inside the robot worker: built, set up, ticked from the worker's loop, halted.

The worker owns the robot's drivers and clock for its whole life; each job builds a fresh
tree over them. A halt stops the tree (every running behaviour's ``terminate()`` runs,
which stops its motion) and then sends stop to every device.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import py_trees

from bookbot_bt.loader import LoadedTree, load_tree
from bookbot_bt.serve.link import NodeState

LOGGER = logging.getLogger("bookbot.serve")

RUNNING = py_trees.common.Status.RUNNING
SUCCESS = py_trees.common.Status.SUCCESS
FAILURE = py_trees.common.Status.FAILURE


class TreeRun:
    """A tree built over the worker's devices, ticked one tick at a time by the caller.

    Raises (on construction):
        BookbotError: the tree or a parameter is invalid (nothing moved).
    """

    def __init__(
        self,
        tree: str | Path,
        params: Mapping[str, Any],
        *,
        drivers: Any,
        clock: Any,
        robot: Any,
        config: Any,
    ) -> None:
        self.loaded: LoadedTree = load_tree(str(tree), dict(params))
        self.drivers = drivers
        # One tree at a time runs in this process: the blackboard starts empty for each.
        py_trees.blackboard.Blackboard.clear()
        self.tree = py_trees.trees.BehaviourTree(self.loaded.root)
        self.tree.setup(clock=clock, drivers=drivers, robot=robot, config=config)
        self.ticks = 0
        self.finished = False

    @property
    def name(self) -> str:
        return self.loaded.name

    @property
    def status(self) -> py_trees.common.Status:
        return self.loaded.root.status

    def tick(self) -> py_trees.common.Status:
        """One tick of the tree (the caller steps the world and the clock)."""
        self.tree.tick()
        self.ticks += 1
        return self.status

    def halt(self) -> None:
        """Stop the tree now: every running behaviour's terminate() runs, then every device
        is told to stop."""
        if self.finished:
            return
        if self.status == RUNNING:
            self.loaded.root.stop(py_trees.common.Status.INVALID)
        for problem in self.drivers.stop_all() if self.drivers is not None else ():
            LOGGER.warning("while stopping the devices: %s", problem)
        self.close()

    def close(self) -> None:
        """Let the behaviours release what they hold (after the end or a halt)."""
        if not self.finished:
            self.finished = True
            with contextlib.suppress(Exception):
                self.tree.shutdown()

    def blackboard(self, key: str, default: Any = None) -> Any:
        return py_trees.blackboard.Blackboard.storage.get(key, default)

    def nodes(self) -> tuple[NodeState, ...]:
        """Every node of the tree, depth first, with its status and feedback."""
        return self.describe(self.loaded)

    @staticmethod
    def describe(loaded: LoadedTree) -> tuple[NodeState, ...]:
        """The nodes of any built tree, depth first, with their statuses and feedback."""
        return tuple(
            NodeState(
                id=node.id,
                parent=node.parent,
                name=node.behaviour.name,
                kind=node.spec.kind,
                status=node.behaviour.status.name,
                feedback=str(node.behaviour.feedback_message or "")[:200],
            )
            for node in loaded.nodes
        )

    def failure_reason(self) -> str:
        """The feedback of the last skill that failed (a recovery's `failure` last)."""
        skills = {node.id for node in self.loaded.skills()}
        failed = [
            node
            for node in self.loaded.nodes
            if node.behaviour.status == FAILURE and node.behaviour.feedback_message
        ]
        chosen = [n for n in failed if n.id in skills and n.spec.kind != "failure"] or failed
        if not chosen:
            return "the tree failed"
        behaviour = chosen[-1].behaviour
        return f"{behaviour.name}: {behaviour.feedback_message}"
