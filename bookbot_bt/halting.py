"""`on_halted` hooks: a node's clean-up subtree, run when the node is halted while running.

A hook may take many ticks (parking the arm), so it cannot run inside the tick that halts
its node. `OnHalted` queues its hook on the run's `HaltHooks` (handed to every node at setup
as ``halt_hooks``); the executive ticks the queued hooks after the tree on every tick, and
only them while the tree itself stands halted, until each one has finished.
"""

from __future__ import annotations

import logging
from typing import Any

import py_trees

LOGGER = logging.getLogger("bookbot.tree")
Status = py_trees.common.Status


class HaltHooks:
    """The hooks of halted nodes still to run, in the order their nodes were halted."""

    def __init__(self) -> None:
        self._queue: list[py_trees.behaviour.Behaviour] = []

    @property
    def pending(self) -> bool:
        return bool(self._queue)

    def add(self, hook: py_trees.behaviour.Behaviour) -> None:
        """Queue ``hook`` to run once from its start (a hook already queued is not doubled)."""
        if hook not in self._queue:
            if hook.status == Status.RUNNING:
                hook.stop(Status.INVALID)
            self._queue.append(hook)

    def tick(self) -> None:
        """Tick each queued hook once; a hook that finished leaves the queue."""
        for hook in list(self._queue):
            hook.tick_once()
            if hook.status != Status.RUNNING:
                LOGGER.info("on_halted %s: %s", hook.name, hook.status.name)
                self._queue.remove(hook)

    def halt(self) -> None:
        """Stop every queued hook (the run is closing and will not tick them again)."""
        for hook in self._queue:
            if hook.status == Status.RUNNING:
                hook.stop(Status.INVALID)
        self._queue.clear()


class OnHalted(py_trees.decorators.Decorator):
    """Mirrors its child; when halted while RUNNING it queues ``hook`` to run once."""

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, hook: py_trees.behaviour.Behaviour
    ) -> None:
        super().__init__(name=name, child=child)
        self.hook = hook
        self.queue: HaltHooks | None = None

    def setup(self, **kwargs: Any) -> None:
        self.queue = kwargs.get("halt_hooks")
        for node in self.hook.iterate():
            node.setup(**kwargs)

    def update(self) -> Status:
        return self.decorated.status

    def stop(self, new_status: Status) -> None:
        halted = new_status == Status.INVALID and self.status == Status.RUNNING
        super().stop(new_status)
        if not halted:
            return
        self.feedback_message = f"halted: running {self.hook.name}"
        if self.queue is not None:
            self.queue.add(self.hook)
        else:  # built by hand, ticked without an executive: the hook gets one tick
            self.hook.tick_once()

    def shutdown(self) -> None:
        for node in self.hook.iterate():
            node.shutdown()
