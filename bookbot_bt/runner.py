"""Running a tree: one clock, a fixed tick rate, a safe stop (ARCHITECTURE.md, One run).

```python
from bookbot_bt.runner import run_tree, RunOptions
result = run_tree("fetch_book", {"book": 2}, RunOptions(seed=3))
result.exit_code   # 0 success, 1 failure, 2 invalid input, 124 timeout, 130 interrupted
```
Under the simulation the clock is simulated and stepped by the runner, as fast as the machine
allows (``realtime`` paces it to the wall clock); on hardware it is the wall clock. On SIGINT,
SIGTERM, an exception or the time limit the tree is halted (every running behaviour's
``terminate()`` runs, then the `on_halted` hooks of the nodes halted), then the drivers are
stopped and closed, and only then does it return. The tree is driven through
`bookbot_bt.api.Executive`, the loop an embedding program would write itself.
"""

from __future__ import annotations

import contextlib
import logging
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import py_trees

from bookbot_bt.api import Executive
from bookbot_bt.clock import Clock, SimClock, WallClock
from bookbot_bt.config import RobotConfig, load_config
from bookbot_bt.errors import BookbotError
from bookbot_bt.loader import LoadedTree, load_tree
from bookbot_bt.observe import Observer, open_sinks
from bookbot_bt.ticktime import TickStats

LOGGER = logging.getLogger("bookbot.runner")

EXIT_SUCCESS = 0
EXIT_FAILURE = 1
EXIT_INVALID = 2
EXIT_TIMEOUT = 124
EXIT_INTERRUPTED = 130

#: The fastest tick rate a run accepts (a faster one only starves the devices' I/O).
MAX_RATE_HZ = 1000.0
#: How far (s) a --realtime run may fall behind its schedule before it warns, once.
BEHIND_WARNING_S = 0.5

#: Blackboard key a tree may write to add its own words to the summary line.
SUMMARY_KEY = "/result/summary"


@dataclass(frozen=True)
class RunOptions:
    """How to run a tree."""

    config_path: str | Path | None = None
    config: RobotConfig | None = None
    seed: int | None = None
    rate_hz: float = 20.0
    timeout_s: float | None = None
    record: str | Path | None = None
    realtime: bool = False
    display: str = "auto"  # auto | live | lines | quiet
    stream: IO[str] | None = None
    on_finish: Callable[[Any, Mapping[str, Any]], None] | None = None
    max_ticks: int | None = None
    drivers: Any = None  # a ready DriverSet to use instead of building one from the config
    clock: Clock | None = None  # with ``drivers``: the clock they were built with
    handle_signals: bool = True  # SIGINT/SIGTERM halt the tree (main thread only)
    halt_timeout_s: float = 10.0  # clock time the `on_halted` hooks get after a halt
    #: A `bookbot_bt.interrupt.Interrupt` installed before the run, so that a signal during
    #: start-up (tree, config, devices) is obeyed too; None: signals count from the loop.
    interrupt: Any = None
    record_force: bool = False  # record even onto a file the run reads or a non-recording
    foxglove_port: int | None = None  # serve the run live to Foxglove on this port (0: any)
    foxglove_host: str = "127.0.0.1"


@dataclass(frozen=True)
class RunResult:
    """How a run ended."""

    tree: str
    status: py_trees.common.Status
    exit_code: int
    ticks: int
    clock_s: float
    wall_s: float
    reason: str = ""
    blackboard: Mapping[str, Any] = field(default_factory=dict)
    parameters: Mapping[str, Any] = field(default_factory=dict)
    tick_stats: TickStats | None = None  # wall time of the tree's ticks
    #: Wall time the simulated world waited, between ticks, for work and frames due
    #: (bookbot_bt.lockstep; 0 on a wall clock).
    lockstep_s: float = 0.0

    @property
    def outcome(self) -> str:
        return {
            EXIT_SUCCESS: "SUCCESS",
            EXIT_FAILURE: "FAILURE",
            EXIT_TIMEOUT: "TIMEOUT",
            EXIT_INTERRUPTED: "INTERRUPTED",
        }.get(self.exit_code, "INVALID")

    def summary(self) -> str:
        """The one summary line printed at the end of a run."""
        extra = self.blackboard.get(SUMMARY_KEY)
        words = f" | {extra}" if isinstance(extra, str) and extra else ""
        why = f" ({self.reason})" if self.reason and self.exit_code != EXIT_SUCCESS else ""
        return (
            f"{self.tree}: {self.outcome}{why} in {self.ticks} ticks, "
            f"clock {self.clock_s:.2f} s, wall {self.wall_s:.2f} s{words}"
        )

    def as_json(self) -> dict[str, Any]:
        from bookbot_bt.record import to_json

        extra = self.blackboard.get(SUMMARY_KEY)
        return {
            "tree": self.tree,
            "result": self.outcome,
            "exit_code": self.exit_code,
            "ticks": self.ticks,
            "clock_s": round(self.clock_s, 6),
            "wall_s": round(self.wall_s, 6),
            "reason": self.reason,
            "parameters": to_json(self.parameters),
            "summary": extra if isinstance(extra, str) else "",
            "tick_ms": self.tick_stats.as_json() if self.tick_stats is not None else None,
            "lockstep_wait_s": round(self.lockstep_s, 6),
        }


class _Stop:
    """Why the loop must stop, set from a signal handler or the loop itself."""

    def __init__(self) -> None:
        self.signal: int | None = None

    def handler(self, signum: int, _frame: Any) -> None:
        if self.signal is None:
            self.signal = signum
        # A second signal does not skip the safe stop: it is noted and ignored.


@contextlib.contextmanager
def _signals(stop: _Stop, enabled: bool = True) -> Iterator[None]:
    if not enabled or threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {sig: signal.signal(sig, stop.handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def run_tree(
    name: str, params: Mapping[str, Any] | None = None, options: RunOptions | None = None
) -> RunResult:
    """Load, set up and run a tree to its end; never raises for a failing tree.

    Raises:
        BookbotError: for invalid input (tree, parameter, config) before anything started.
    """
    options = options or RunOptions()
    if not 0 < options.rate_hz <= MAX_RATE_HZ:  # nan fails this too
        raise BookbotError(f"--rate must be in (0, {MAX_RATE_HZ:g}] Hz, got {options.rate_hz}")
    if options.timeout_s is not None and not 0 < options.timeout_s < math.inf:
        raise BookbotError(f"--timeout must be a finite number > 0, got {options.timeout_s}")
    interrupt = options.interrupt
    tree = load_tree(name, params or {})
    if interrupt is not None:
        interrupt.check("loading the tree")
    config = options.config or load_config(options.config_path)
    if interrupt is not None:
        interrupt.check("reading the configuration")
    if options.seed is not None:
        config = config.with_sim(seed=options.seed)
    needs_drivers = any(node.behaviour.spec.uses_drivers for node in _skill_nodes(tree))
    needs_robot = any(node.behaviour.spec.uses_robot for node in _skill_nodes(tree))
    clock: Clock = options.clock or (SimClock() if config.simulated else WallClock())
    sinks = open_sinks(tree, config, options)  # a refused --record stops here, nothing moved
    drivers = options.drivers
    try:
        if drivers is None and needs_drivers:
            drivers = _build_drivers(config, clock, interrupt)
    except BaseException:
        for sink in sinks:
            sink.close()
        raise
    return _Run(tree, config, clock, drivers, needs_robot, options, sinks).execute()


def _skill_nodes(tree: LoadedTree) -> list[Any]:
    return [node for node in tree.skills() if hasattr(node.behaviour, "spec")]


def _build_drivers(config: RobotConfig, clock: Clock, interrupt: Any = None) -> Any:
    from bookbot_bt.drivers.factory import build_drivers

    return build_drivers(config, clock, interrupt=interrupt)


class _Run:
    def __init__(
        self,
        tree: LoadedTree,
        config: RobotConfig,
        clock: Clock,
        drivers: Any,
        needs_robot: bool,
        options: RunOptions,
        sinks: list[Any] | None = None,
    ) -> None:
        self.tree = tree
        self.config = config
        self.clock = clock
        self.drivers = drivers
        self.needs_robot = needs_robot
        self.options = options
        self.stream = options.stream or sys.stdout
        self.sinks = sinks
        self.ticks = 0  # ticks done so far, for a run that ends in an exception
        self._warned_behind = False

    def execute(self) -> RunResult:
        stop = self.options.interrupt or _Stop()  # a signal before the loop is obeyed at once
        observer = Observer(
            self.tree,
            self.options,
            self.stream,
            seed=self.config.sim.get("seed"),
            sinks=self.sinks,
            config=self.config,
        )
        self.drivers = observer.tap(self.drivers)  # camera frames to MCAP/Foxglove too
        executive = Executive(
            self.tree, clock=self.clock, drivers=self.drivers, config=self.config, owns_drivers=True
        )
        wall_start = time.monotonic()
        ticks, status, exit_code, reason = 0, py_trees.common.Status.INVALID, EXIT_FAILURE, ""
        handle = self.options.handle_signals
        try:
            with _signals(stop, handle):
                executive.robot = self._robot() if self.needs_robot else None
                executive.setup()
                ticks, exit_code, reason = self._loop(executive, observer, stop, wall_start)
                status = executive.status
                if exit_code != EXIT_SUCCESS and exit_code != EXIT_FAILURE:
                    observer.halt(self.clock.now(), ticks, reason)
                    executive.halt()
                ticks = self._run_hooks(executive, observer, ticks, wall_start)
        except Exception as error:  # the safe stop runs whatever went wrong
            LOGGER.exception("the run failed")
            ticks = self.ticks
            reason = f"{type(error).__name__}: {error}"
            exit_code = (
                EXIT_INVALID if isinstance(error, BookbotError) and ticks == 0 else EXIT_FAILURE
            )
            with contextlib.suppress(Exception):
                observer.halt(self.clock.now(), ticks, reason)
                executive.halt()
        finally:
            with _signals(_Stop(), handle):  # signals during shutdown are ignored, not obeyed
                blackboard = executive.blackboard()
                self._finish(executive, blackboard)
        result = RunResult(
            tree=self.tree.name,
            status=status,
            exit_code=exit_code,
            ticks=ticks,
            clock_s=self.clock.now(),
            wall_s=time.monotonic() - wall_start,
            reason=reason,
            blackboard=blackboard,
            parameters=dict(self.tree.file.values),
            tick_stats=executive.tick_stats(),
            lockstep_s=executive.lockstep_s,
        )
        observer.end(result)
        return result

    def _robot(self) -> Any:
        from bookbot_bt.kinematics import Robot

        return Robot.load(self.config.robot_description_path)

    def _loop(
        self, executive: Executive, observer: Observer, stop: _Stop, wall_start: float
    ) -> tuple[int, int, str]:
        ticks = 0
        while True:
            if stop.signal is not None:
                return ticks, EXIT_INTERRUPTED, f"interrupted by {signal.Signals(stop.signal).name}"
            now_s = self.clock.now()
            if self.options.timeout_s is not None and now_s >= self.options.timeout_s:
                return ticks, EXIT_TIMEOUT, f"run timed out after {self.options.timeout_s:g} s"
            if self.options.max_ticks is not None and ticks >= self.options.max_ticks:
                return ticks, EXIT_TIMEOUT, f"stopped after {ticks} ticks"
            self.ticks = ticks + 1  # a tick that raises still counts
            status = executive.tick()
            ticks += 1
            observer.tick(ticks, now_s)
            if status == py_trees.common.Status.SUCCESS:
                return ticks, EXIT_SUCCESS, ""
            if status == py_trees.common.Status.FAILURE:
                return ticks, EXIT_FAILURE, _failure_reason(self.tree)
            self._pace(ticks, wall_start)

    def _pace(self, ticks: int, wall_start: float) -> None:
        """Wait for the next tick: advance the simulated clock, or sleep on the wall clock."""
        period_s = 1.0 / self.options.rate_hz
        if isinstance(self.clock, SimClock):
            self.clock.advance_to(max(self.clock.now(), ticks * period_s))  # no float drift
            if self.options.realtime:
                self._behind(_sleep_until(wall_start + self.clock.now()))
        else:
            self._behind(_sleep_until(wall_start + ticks * period_s))

    def _behind(self, late_s: float) -> None:
        """Warn once when the ticks fall behind the wall clock (a rate the tree cannot keep)."""
        if late_s > BEHIND_WARNING_S and not self._warned_behind:
            self._warned_behind = True
            LOGGER.warning(
                "falling behind: %.2f s late at %g Hz; the ticks take longer than their period",
                late_s,
                self.options.rate_hz,
            )

    def _run_hooks(
        self, executive: Executive, observer: Observer, ticks: int, wall_start: float
    ) -> int:
        """Tick the `on_halted` hooks of a halt until they finish or their time is up."""
        deadline_s = self.clock.now() + self.options.halt_timeout_s
        while executive.halting:
            if self.clock.now() >= deadline_s:
                LOGGER.warning(
                    "on_halted hooks still running after %g s", self.options.halt_timeout_s
                )
                break
            self._pace(ticks, wall_start)
            self.ticks = ticks + 1
            executive.tick()
            ticks += 1
            observer.tick(ticks, self.clock.now())
        return ticks

    def _finish(self, executive: Executive, blackboard: Mapping[str, Any]) -> None:
        if self.drivers is not None and self.options.on_finish is not None:
            try:
                self.options.on_finish(self.drivers, blackboard)
            except Exception:
                LOGGER.exception("on_finish failed")
        for problem in executive.close():
            LOGGER.warning("while closing: %s", problem)


def _failure_reason(tree: LoadedTree) -> str:
    """Why a tree failed: the feedback of the last failed skill that drives the robot, else
    of a skill that did not fail on purpose (a recovery's `failure`), else of any node."""
    failed = [
        node
        for node in tree.nodes
        if node.behaviour.status == py_trees.common.Status.FAILURE
        and node.behaviour.feedback_message
    ]
    skill_ids = {node.id for node in tree.skills()}
    skills = [node for node in failed if node.id in skill_ids]
    robot = [node for node in skills if node.behaviour.spec.uses_drivers]  # type: ignore[attr-defined]
    telling = [node for node in skills if node.spec.kind != "failure"]  # not a failure on purpose
    for group in (robot, telling, skills, failed):
        if group:
            behaviour = group[-1].behaviour
            return f"{behaviour.name}: {behaviour.feedback_message}"
    return ""


def _sleep_until(deadline: float) -> float:
    """Sleep until ``deadline`` (monotonic s); returns how late it already was (s)."""
    delay = deadline - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    return max(0.0, -delay)
