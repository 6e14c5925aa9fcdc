"""What happened inside one tick, in order: each node visited, each status it took.

py_trees reports only the final statuses; a tick's own order (a child finishing before
its sequence, a preempted branch halted before the new one starts) is seen by wrapping
each node's ``tick`` (a node yields itself right after its status is decided) and ``stop``
(halts and finishes) on the instance. `TickEvents.detach` puts the class methods back.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any

import py_trees


class TickEvents:
    """Collects (node id, status) in the order they happen, and the nodes visited."""

    def __init__(self, nodes: Sequence[tuple[str, py_trees.behaviour.Behaviour]]) -> None:
        self.nodes = list(nodes)
        self.events: list[tuple[str, str]] = []
        self.visited: list[str] = []
        for node_id, behaviour in self.nodes:
            self._wrap(node_id, behaviour)

    def _wrap(self, node_id: str, behaviour: py_trees.behaviour.Behaviour) -> None:
        tick: Callable[[], Iterator[py_trees.behaviour.Behaviour]] = behaviour.tick
        stop: Callable[[py_trees.common.Status], None] = behaviour.stop
        events, visited = self.events, self.visited

        def ticked() -> Iterator[py_trees.behaviour.Behaviour]:
            for node in tick():
                if node is behaviour:
                    visited.append(node_id)
                    events.append((node_id, behaviour.status.name))
                yield node

        def stopped(new_status: py_trees.common.Status = py_trees.common.Status.INVALID) -> None:
            stop(new_status)
            events.append((node_id, behaviour.status.name))

        setattr(behaviour, "tick", ticked)  # noqa: B010  (an instance attribute on purpose)
        setattr(behaviour, "stop", stopped)  # noqa: B010

    def take(self) -> tuple[list[tuple[str, str]], list[str]]:
        """The events and visits since the last call (and forget them)."""
        events, visited = list(self.events), list(dict.fromkeys(self.visited))
        self.events.clear()
        self.visited.clear()
        return events, visited

    def detach(self) -> None:
        for _, behaviour in self.nodes:
            for name in ("tick", "stop"):
                vars(behaviour).pop(name, None)


def describe(behaviour: Any) -> tuple[str, str]:
    """A behaviour's class (module.name) and category: composite, decorator or behaviour."""
    cls = type(behaviour)
    if isinstance(behaviour, py_trees.composites.Composite):
        category = "composite"
    elif isinstance(behaviour, py_trees.decorators.Decorator):
        category = "decorator"
    else:
        category = "behaviour"
    return f"{cls.__module__}.{cls.__qualname__}", category
