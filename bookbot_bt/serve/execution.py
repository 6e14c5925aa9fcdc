"""One tree run inside the robot worker, through the embedding API (`bookbot_bt.api`).

The worker owns the robot's drivers and clock for its whole life; each job builds a fresh
tree over them and ticks it from the worker's loop (the executive steps the world to the
clock's time before each tick). A halt stops the tree at once: every running behaviour's
``terminate()`` runs, which stops its motion, and then every device is told to stop. A
gentle stop (a reader's cancel) also lets the halted nodes' ``on_halted`` hooks finish.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import py_trees

from bookbot_bt import api
from bookbot_bt.clock import SimClock
from bookbot_bt.loader import LoadedTree
from bookbot_bt.serve.link import NodeState

LOGGER = logging.getLogger("bookbot.serve")

RUNNING = api.Status.RUNNING
SUCCESS = api.Status.SUCCESS
FAILURE = api.Status.FAILURE

#: The longest time (robot's clock) the ``on_halted`` hooks of a gentle stop may take.
HOOKS_LIMIT_S = 30.0


class TreeRun:
    """A tree built over the worker's devices, ticked one tick at a time by the caller.

    Raises (on construction):
        BookbotError: the tree or a parameter is invalid (nothing moved).
    """

    def __init__(
        self,
        tree: str | Path | Mapping[str, Any],
        params: Mapping[str, Any],
        *,
        drivers: Any,
        clock: Any,
        robot: Any,
        config: Any,
        rate_hz: float = 20.0,
    ) -> None:
        self.executive = api.build(
            tree if isinstance(tree, Mapping) else str(tree),
            dict(params),
            clock=clock,
            drivers=drivers,
            robot=robot,
            config=config,
        )
        self.drivers = drivers
        self.clock = clock
        self.period_s = 1.0 / rate_hz
        self.executive.setup()
        self.finished = False
        self.final: dict[str, Any] = {}  # the blackboard as the run left it
        loaded = self.executive.tree
        skill_ids = {node.id for node in loaded.skills()}
        # Skills that can tell why an attempt failed (a recovery's `failure` cannot).
        self._telling = [
            node for node in loaded.nodes if node.id in skill_ids and node.spec.kind != "failure"
        ]
        self.last_failure = ""  # "Skill: why" of the latest skill seen failing

    @property
    def name(self) -> str:
        return self.executive.tree.name

    @property
    def ticks(self) -> int:
        return self.executive.ticks

    @property
    def status(self) -> py_trees.common.Status:
        return self.executive.status

    def tick(self) -> py_trees.common.Status:
        """Step the world to the clock's time and tick the tree once."""
        status = self.executive.tick()
        for node in self._telling:
            behaviour = node.behaviour
            if behaviour.status == FAILURE and behaviour.feedback_message:
                self.last_failure = f"{behaviour.name}: {behaviour.feedback_message}"
        return status

    def halt(self, *, gently: bool = False) -> None:
        """Stop the tree now: every running behaviour's terminate() runs, then every device
        is told to stop. ``gently``: first let the ``on_halted`` hooks finish."""
        if self.finished:
            return
        self.executive.halt()
        if gently:
            self._run_hooks()
        for problem in self.drivers.stop_all() if self.drivers is not None else ():
            LOGGER.warning("while stopping the devices: %s", problem)
        self.close()

    def _run_hooks(self) -> None:
        start_s = self.clock.now()
        while self.executive.halting and self.clock.now() - start_s < HOOKS_LIMIT_S:
            self.executive.tick()
            if isinstance(self.clock, SimClock):
                self.clock.advance(self.period_s)
            else:
                time.sleep(self.period_s)

    def close(self) -> None:
        """Shut the tree down (after its end or a halt); the worker keeps the drivers."""
        if not self.finished:
            self.finished = True
            self.final = self.executive.blackboard()
            for problem in self.executive.close():
                LOGGER.warning("while closing tree %s: %s", self.name, problem)

    def blackboard(self, key: str, default: Any = None) -> Any:
        """A blackboard value of this run (as it ended, once it has)."""
        if self.finished:
            return self.final.get(key, default)
        return py_trees.blackboard.Blackboard.storage.get(key, default)

    def nodes(self) -> tuple[NodeState, ...]:
        """Every node of the tree, depth first, with its status and feedback."""
        return self.describe(self.executive.tree)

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
        """Why the tree failed: the latest skill seen failing during the run (retries reset
        the nodes' statuses), else the last failed node with a message."""
        if self.last_failure:
            return self.last_failure
        loaded = self.executive.tree
        skills = {node.id for node in loaded.skills()}
        failed = [
            node
            for node in loaded.nodes
            if node.behaviour.status == FAILURE and node.behaviour.feedback_message
        ]
        chosen = [n for n in failed if n.id in skills and n.spec.kind != "failure"] or failed
        if not chosen:
            return "the tree failed"
        behaviour = chosen[-1].behaviour
        return f"{behaviour.name}: {behaviour.feedback_message}"
