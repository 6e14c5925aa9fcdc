"""Decorators that read the executive's clock instead of `time.monotonic()`."""

from __future__ import annotations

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
