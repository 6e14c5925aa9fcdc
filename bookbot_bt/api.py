"""Embedding the executive: load a tree, build it, tick it from your own loop, halt it.

```python
from bookbot_bt import api
from bookbot_bt.clock import SimClock

clock = SimClock()
ex = api.build({"tree": "hello", "root": {"wait": {"seconds": 0.5}}}, clock=clock)
with ex:                                  # setup() now, close() at the end
    while ex.tick() is api.Status.RUNNING:   # your loop, your rate
        clock.advance(0.1)
print(ex.status, ex.ticks)                   # Status.SUCCESS 6
```
A tree comes from a name, a path or a mapping (a tree file's content as data). Nothing here
touches process-wide state beyond the tree's own blackboard keys: py_trees' blackboard of
other trees is left alone and no signal handler is installed (`bookbot_bt.runner.run_tree`,
built on this module, installs them when asked).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

import py_trees

from bookbot_bt import lockstep
from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.config import RobotConfig, load_config
from bookbot_bt.errors import BookbotError
from bookbot_bt.halting import HaltHooks
from bookbot_bt.loader import LoadedTree, load_document, load_tree
from bookbot_bt.registry import Registry
from bookbot_bt.ticktime import NodeTimer, TickStats, TickTimer

Status = py_trees.common.Status

__all__ = [
    "Executive",
    "NodeState",
    "Status",
    "TickStats",
    "TreeSnapshot",
    "build",
    "load",
]


def load(
    source: str | Path | Mapping[str, Any] | LoadedTree,
    params: Mapping[str, Any] | None = None,
    *,
    registry: Registry | None = None,
) -> LoadedTree:
    """A checked, built tree from a name, a path or a mapping; TreeLoadError lists problems."""
    if isinstance(source, LoadedTree):
        return source
    if isinstance(source, Mapping):
        return load_document(source, params or {}, registry=registry)
    return load_tree(str(source), params or {}, registry=registry)


@dataclass(frozen=True)
class NodeState:
    """One node of a snapshot."""

    id: str
    name: str
    kind: str
    parent: str | None
    status: str
    feedback: str


@dataclass(frozen=True)
class TreeSnapshot:
    """The whole tree after a tick: what a viewer draws."""

    tree: str
    tick: int
    clock_s: float
    status: str
    nodes: tuple[NodeState, ...]


class Executive:
    """One built tree with its clock and devices, ticked by the caller.

    Lifecycle: ``setup()`` (hands clock, drivers, robot and config to every node), then
    ``tick()`` as often as the caller likes, ``halt()`` to stop it (every running node's
    ``terminate()`` runs; `on_halted` hooks then run on the following ticks), ``close()``
    to shut the tree down and close the drivers the executive built itself.
    """

    def __init__(
        self,
        tree: LoadedTree,
        *,
        clock: Clock,
        drivers: Any = None,
        robot: Any = None,
        config: RobotConfig | None = None,
        owns_drivers: bool = False,
        blackboard: Mapping[str, Any] | None = None,
    ) -> None:
        self.tree = tree
        self.clock = clock
        self.drivers = drivers
        self.robot = robot
        self.config = config
        self.owns_drivers = owns_drivers
        self.initial = dict(blackboard or {})
        self.bt = py_trees.trees.BehaviourTree(tree.root)
        self.hooks = HaltHooks()
        self.timer = TickTimer()
        self.node_timer = NodeTimer()
        self.bt.visitors.append(self.node_timer)
        self.ticks = 0
        self.lockstep_s = 0.0  # wall time spent waiting for held work between ticks
        self._set_up = False
        self._closed = False

    # -- lifecycle -------------------------------------------------------------------------
    def setup(self) -> None:
        """Give every node the run's clock, drivers, robot and config; start afresh."""
        if self._set_up:
            return
        for key in self.keys():
            py_trees.blackboard.Blackboard.unset(key)
        for key, value in self.initial.items():
            py_trees.blackboard.Blackboard.set(key, value)
        self.bt.setup(
            clock=self.clock,
            drivers=self.drivers,
            robot=self.robot,
            config=self.config,
            halt_hooks=self.hooks,
        )
        self._set_up = True

    def tick(self) -> Status:
        """Step the drivers to the clock's time, tick the tree once, return its status.

        Under a `SimClock` it first waits, clock stopped, for the offloaded work and camera
        frames due by now (`bookbot_bt.lockstep`; the wall time is added to `lockstep_s`),
        so that the tree's tick only polls and a run repeats for a seed.

        `on_halted` hooks queued by nodes halted are ticked after the tree; once the tree has
        stopped (halted or finished) while hooks still run, only the hooks are ticked.
        """
        if self._closed:
            raise BookbotError(f"tree {self.tree.name}: tick after close()")
        self.setup()
        # Lockstep, between ticks: under a simulated clock, wait (clock stopped) for the
        # work and frames due by now, so that the tick below only polls (lockstep.py).
        self.lockstep_s += lockstep.settle(self.clock)
        if self.drivers is not None:
            self.drivers.step(self.clock.now())
        start = time.perf_counter()
        self.node_timer.heaviest = ""
        if not self.halting:  # once the hooks are done, a tick after the end starts afresh
            self.bt.tick()
        self.hooks.tick()
        self.timer.add(time.perf_counter() - start, self.node_timer.heaviest)
        self.ticks += 1
        return self.status

    def halt(self) -> None:
        """Stop the tree now: every running node's ``terminate()`` runs (a safe stop).

        `on_halted` hooks of the nodes halted run on the following ticks, the tree not;
        `halting` says when they are done. A tick after that starts the tree afresh.
        """
        if self.bt.root.status == Status.RUNNING:
            self.bt.root.stop(Status.INVALID)

    @property
    def halting(self) -> bool:
        """Whether the tree has stopped (halted or finished) and `on_halted` hooks still run:
        keep ticking until this is False."""
        return self.hooks.pending and self.bt.root.status != Status.RUNNING

    def close(self) -> list[str]:
        """Halt, shut the tree down, close owned drivers; returns problems met on the way."""
        if self._closed:
            return []
        problems: list[str] = []
        self.halt()
        self.hooks.halt()
        try:
            self.bt.shutdown()
        except Exception as error:  # a failing shutdown must not keep the drivers open
            problems.append(f"tree shutdown: {type(error).__name__}: {error}")
        if self.owns_drivers and self.drivers is not None:
            problems.extend(str(problem) for problem in self.drivers.close_all())
        keys = self.keys()
        for client in self._clients():
            _unregister(client)
        for key in keys:
            py_trees.blackboard.Blackboard.unset(key)
        self._closed = True
        return problems

    def __enter__(self) -> Executive:
        self.setup()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()

    # -- reading it ------------------------------------------------------------------------
    @property
    def status(self) -> Status:
        return self.bt.root.status

    def keys(self) -> tuple[str, ...]:
        """Every blackboard key the tree's nodes read or write (after remapping)."""
        keys = {key for client in self._clients() for key in client.remappings.values()}
        return tuple(sorted(keys | set(self.initial)))

    def blackboard(self) -> dict[str, Any]:
        """The tree's keys that hold a value, with their values."""
        storage = py_trees.blackboard.Blackboard.storage
        return {key: storage[key] for key in self.keys() if key in storage}

    def tick_stats(self) -> TickStats:
        """Wall time of the tree's ticks so far (drivers' stepping excluded)."""
        return self.timer.stats()

    def snapshot(self) -> TreeSnapshot:
        nodes = tuple(
            NodeState(
                node.id,
                node.behaviour.name,
                node.spec.kind,
                node.parent,
                node.behaviour.status.name,
                node.behaviour.feedback_message,
            )
            for node in self.tree.nodes
        )
        return TreeSnapshot(self.tree.name, self.ticks, self.clock.now(), self.status.name, nodes)

    def _clients(self) -> list[py_trees.blackboard.Client]:
        behaviours = [node.behaviour for node in self.tree.nodes]
        return [client for behaviour in behaviours for client in behaviour.blackboards]


def _unregister(client: py_trees.blackboard.Client) -> None:
    """Remove a blackboard client and its keys' metadata (not the values).

    `Client.unregister` raises for a key registered for both reading and writing (it drops
    the key twice), so each key goes once here.
    """
    for key in set(client.read) | set(client.write) | set(client.exclusive):
        client.unregister_key(key, clear=False, update_namespace_cache=False)
    py_trees.blackboard.Blackboard.clients.pop(client.unique_identifier, None)


def build(
    source: str | Path | Mapping[str, Any] | LoadedTree,
    params: Mapping[str, Any] | None = None,
    *,
    registry: Registry | None = None,
    clock: Clock | None = None,
    drivers: Any = None,
    robot: Any = None,
    config: RobotConfig | None = None,
    blackboard: Mapping[str, Any] | None = None,
) -> Executive:
    """Load ``source`` and make it ready to tick.

    Args:
        source: a tree name, a path, a mapping, or a tree `load` returned.
        params: the tree's parameter values.
        registry: the skills to build from (default: every installed skill).
        clock: the run's clock; required with ``drivers`` (the one they were built with).
            Default: a `WallClock`, time that passes by itself (a simulated robot then
            moves in real time); hand in a `SimClock` and advance it to run faster.
        drivers: a ready `DriverSet`; default: built from ``config`` when a skill needs
            devices, and then closed by `Executive.close`.
        robot: the kinematic model; default: loaded from ``config`` when a skill needs it.
        config: the robot configuration (default: the embedded simulation).
        blackboard: values to put on the blackboard before the first tick.
    """
    tree = load(source, params, registry=registry)
    if drivers is not None and clock is None:
        raise BookbotError("api.build: pass the clock the drivers were built with (clock=...)")
    config = config or load_config(None)
    clock = clock or WallClock()
    specs = [node.behaviour.spec for node in tree.skills() if hasattr(node.behaviour, "spec")]
    if robot is None and any(spec.uses_robot for spec in specs):
        from bookbot_bt.kinematics import Robot

        robot = Robot.load(config.robot_description_path)
    owns = False
    if drivers is None and any(spec.uses_drivers for spec in specs):
        from bookbot_bt.drivers.factory import build_drivers

        drivers, owns = build_drivers(config, clock), True
    return Executive(
        tree,
        clock=clock,
        drivers=drivers,
        robot=robot,
        config=config,
        owns_drivers=owns,
        blackboard=blackboard,
    )
