"""`StepSkill`: a skill written as a generator of steps, one step per tick.

A skill that waits on devices reads best as a straight sequence: plan, start the arm,
wait until it arrives, switch the laser on, take a frame. `StepSkill.steps()` is that
sequence as a generator; each ``yield`` ends the tick with RUNNING, so nothing blocks.
Returning ends the skill with SUCCESS; raising `SkillFailed` (or any `BookbotError`:
a driver, planning or perception error) ends it with FAILURE and the reason as the
feedback message. When the tree preempts the skill, `terminate()` stops every device
whose goal it started and that is still running, and closes the generator.

Stopping tries every such device even when one of them fails to stop (a device lost
mid-run): each failure is logged with the device's name and joins the skill's reason, so
the run ends FAILURE saying which device was lost, never with an escaped exception.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from typing import Any

import py_trees

from bookbot_bt.drivers.interfaces import Device, GoalStatus
from bookbot_bt.errors import BookbotError
from bookbot_bt.skills.base import Skill

Steps = Iterator[None]

LOGGER = logging.getLogger("bookbot.skills")


class SkillFailed(BookbotError):
    """A skill cannot reach its goal; the message says why (it becomes the feedback)."""


class StepSkill(Skill):
    """Base of the skills that drive devices; subclasses write `steps()`.

    The class defines no ``spec``, so the registry does not list it.
    """

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        if self.drivers is not None:
            self.preload()

    def preload(self) -> None:
        """Load, at setup, the run's read-only data the first tick would otherwise load
        (the library map and the sensor: a YAML parse each, tens of ms); a problem is left
        to the tick that needs the data, which reports it."""
        from bookbot_bt.skills.support.context import library_map, sensor_model

        for load in (library_map, sensor_model):
            try:
                load(self.config)
            except Exception:
                continue

    def initialise(self) -> None:
        self._active: list[Device] = []
        self._steps: Steps | None = self.steps()
        self.feedback_message = ""

    def steps(self) -> Steps:
        """The skill's work; ``yield`` whenever it must wait for the next tick."""
        raise NotImplementedError(f"{type(self).__name__} must define steps()")

    def update(self) -> py_trees.common.Status:
        if self._steps is None:
            return py_trees.common.Status.FAILURE
        try:
            next(self._steps)
        except StopIteration:
            self._steps = None
            return py_trees.common.Status.SUCCESS
        except BookbotError as error:
            self._steps = None
            problems = self._stop_active()
            lost = f"; then {'; '.join(problems)}" if problems else ""
            self.feedback_message = f"{error}{lost}"
            self.logger.debug(f"failed: {self.feedback_message}")
            return py_trees.common.Status.FAILURE
        return py_trees.common.Status.RUNNING

    def terminate(self, new_status: py_trees.common.Status) -> None:
        steps, self._steps = getattr(self, "_steps", None), None
        if new_status == py_trees.common.Status.INVALID:
            self._stop_active()
            self.on_preempted()
        self._active = []
        if steps is not None:
            steps.close()

    def _stop_active(self) -> list[str]:
        """Stop every device this skill started, each tried; the failures, in words."""
        problems = []
        for device in reversed(getattr(self, "_active", [])):
            try:
                device.stop()
            except Exception as error:  # every device is tried; none may escape the tick
                problems.append(f"{device.name} failed to stop ({error})")
                LOGGER.error("%s: %s failed to stop: %s", self.name, device.name, error)
        self._active = []
        return problems

    def on_preempted(self) -> None:
        """Undo what is not a device goal when preempted (the laser, say). Optional."""

    # -- helpers for steps() --------------------------------------------------------

    def await_goal(
        self,
        device: Device,
        start: Callable[[], Any],
        what: str,
        watch: Callable[[], None] | None = None,
    ) -> Steps:
        """Start a device goal with ``start()`` and yield until it is done.

        ``watch()``, when given, runs on every tick while the goal runs and may raise
        `SkillFailed` (a book slipping out while the arm pulls); the device is then
        stopped before the skill fails.

        Raises:
            SkillFailed: the device reports the goal failed (its reason is kept).
        """
        start()
        self._active.append(device)
        self.feedback_message = what
        while True:
            status: GoalStatus = device.status()
            if status.done:
                self._active.remove(device)
                return
            if status.failed:
                self._active.remove(device)
                raise SkillFailed(f"{what}: {device.name} failed: {status.reason}")
            if not status.running:
                self._active.remove(device)
                raise SkillFailed(f"{what}: {device.name} dropped the goal")
            if watch is not None:
                watch()
            yield

    def wait_s(self, seconds: float) -> Steps:
        """Yield until ``seconds`` of clock time have passed (at least one tick)."""
        until_s = self.clock.now() + seconds
        yield
        while self.clock.now() < until_s - 1e-9:
            yield
