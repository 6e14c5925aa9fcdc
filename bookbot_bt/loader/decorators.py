"""The executive's own decorators: timed on its clock, counts of -1 for ever, `guard`."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import py_trees

from bookbot_bt.clock import Clock, SimClock


class ClockTimeout(py_trees.decorators.Decorator):
    """Like `py_trees.decorators.Timeout`, timed on the clock handed in at setup."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration_s: float) -> None:
        super().__init__(name=name, child=child)
        self.duration_s = duration_s
        self.clock: Clock = SimClock()
        self._finish_s = 0.0

    def setup(self, **kwargs: Any) -> None:
        self.clock = kwargs.get("clock", self.clock)

    def initialise(self) -> None:
        self._finish_s = self.clock.now() + self.duration_s
        self.feedback_message = ""

    def update(self) -> py_trees.common.Status:
        now_s = self.clock.now()
        if self.decorated.status == py_trees.common.Status.RUNNING and now_s >= self._finish_s:
            self.feedback_message = f"timed out after {self.duration_s:g} s"
            self.decorated.stop(py_trees.common.Status.INVALID)
            return py_trees.common.Status.FAILURE
        if self.decorated.status == py_trees.common.Status.RUNNING:
            self.feedback_message = f"{self._finish_s - now_s:.1f} s left"
        return self.decorated.status


class Retry(py_trees.decorators.Retry):
    """`py_trees.decorators.Retry`, where ``num_failures`` -1 retries for ever."""

    def update(self) -> py_trees.common.Status:
        if self.num_failures >= 0 or self.decorated.status != py_trees.common.Status.FAILURE:
            return super().update()
        self.failures += 1
        self.feedback_message = f"attempt {self.failures} failed, trying again (for ever)"
        return py_trees.common.Status.RUNNING


class UntilFailure(py_trees.decorators.Decorator):
    """Tick the child again after each success; SUCCESS once it fails (the loop is over)."""

    def initialise(self) -> None:
        self.rounds = 0

    def update(self) -> py_trees.common.Status:
        status = self.decorated.status
        if status == py_trees.common.Status.FAILURE:
            self.feedback_message = f"child failed after {self.rounds} successes: done"
            return py_trees.common.Status.SUCCESS
        if status == py_trees.common.Status.SUCCESS:
            self.rounds += 1
            self.feedback_message = f"{self.rounds} successes, again"
        return py_trees.common.Status.RUNNING


class Guard(py_trees.composites.Sequence):
    """`guard: {while: CONDITION, child: NODE}`: the condition is ticked before the child on
    every tick (a sequence without memory of the two); the tick it does not succeed, the
    running child is halted (its ``terminate()`` runs) and the guard fails. py_trees'
    EternalGuard, BehaviorTree.CPP's ``_while``."""

    def __init__(
        self,
        name: str,
        condition: py_trees.behaviour.Behaviour,
        child: py_trees.behaviour.Behaviour,
    ) -> None:
        super().__init__(name, memory=False, children=[condition, child])

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        yield from super().tick()
        condition = self.children[0]
        if condition.status == py_trees.common.Status.FAILURE:
            self.feedback_message = f"{condition.name} failed: {condition.feedback_message}"
        else:
            self.feedback_message = ""
