"""The embedding API: load from a name, a path or a mapping; tick, halt, read; no side effects."""

from __future__ import annotations

import re
import signal
import textwrap
import time
from pathlib import Path
from typing import Any

import py_trees
import pytest

from bookbot_bt import api
from bookbot_bt.clock import SimClock
from bookbot_bt.errors import BookbotError
from bookbot_bt.loader import TreeLoadError
from bookbot_bt.registry import RegistryError, load_registry
from bookbot_bt.skills import Skill, SkillSpec

DOC = Path(__file__).resolve().parents[2] / "docs" / "embedding.md"
Status = py_trees.common.Status

WAIT_THEN_RUN = {
    "tree": "wait_then_run",
    "root": {"sequence": [{"wait": {"seconds": 0.2}}, {"running": {}}]},
}


def test_the_documented_example_runs() -> None:
    text = DOC.read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    exec(compile(block, str(DOC), "exec"), {})


def test_the_module_docstring_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    (block,) = re.findall(r"```python\n(.*?)```", api.__doc__ or "", flags=re.S)
    exec(compile(block, api.__file__, "exec"), {})
    assert capsys.readouterr().out == "Status.SUCCESS 6\n"


def test_a_tree_from_a_name_a_path_and_a_mapping(tmp_path: Path) -> None:
    assert api.load("demo").name == "demo"
    path = tmp_path / "mine.yaml"
    path.write_text("tree: mine\nroot: {success: {}}\n")
    assert api.load(path).name == "mine"
    assert api.load(str(path)).name == "mine"
    loaded = api.load({"tree": "inline", "root": {"log": {"message": "hi"}}})
    assert loaded.name == "inline"
    assert [node.spec.kind for node in loaded.nodes] == ["log"]


def test_a_mapping_with_problems_reports_each_one() -> None:
    with pytest.raises(TreeLoadError) as caught:
        api.load({"tree": "bad", "root": {"sequence": [{"sucess": {}}, {"wait": {"secs": 1}}]}})
    text = str(caught.value)
    assert "<tree bad>:" in text and "did you mean success" in text and "'secs'" in text


def test_tick_from_the_callers_loop_then_halt() -> None:
    clock = SimClock()
    ex = api.build(WAIT_THEN_RUN, clock=clock)
    statuses = []
    for _ in range(6):
        statuses.append(ex.tick())
        clock.advance(0.1)
    assert statuses == [Status.RUNNING] * 6
    running = ex.tree.nodes[-1].behaviour
    assert running.status == Status.RUNNING  # the wait is over: `running` has the tick
    ex.halt()
    assert (ex.status, running.status) == (Status.INVALID, Status.INVALID)
    assert not ex.halting
    assert ex.ticks == 6 and ex.tick_stats().count == 6
    snapshot = ex.snapshot()
    assert [n.status for n in snapshot.nodes] == ["INVALID"] * 3
    assert snapshot.clock_s == pytest.approx(0.6)
    ex.close()
    with pytest.raises(BookbotError):
        ex.tick()


def test_drivers_are_stepped_to_the_callers_clock() -> None:
    class Devices:
        def __init__(self) -> None:
            self.steps: list[float] = []
            self.closed = False

        def step(self, now_s: float) -> None:
            self.steps.append(now_s)

        def close_all(self) -> list[str]:
            self.closed = True
            return []

    devices, clock = Devices(), SimClock(5.0)
    with pytest.raises(BookbotError, match="clock"):
        api.build(WAIT_THEN_RUN, drivers=devices)
    with api.build(WAIT_THEN_RUN, drivers=devices, clock=clock) as ex:
        ex.tick()
        clock.advance(0.5)
        ex.tick()
    assert devices.steps == [5.0, 5.5]
    assert not devices.closed  # the caller's devices stay the caller's


def test_no_global_side_effects() -> None:
    other = py_trees.blackboard.Client(name="another tree")
    other.register_key("/other/value", access=py_trees.common.Access.WRITE)
    other.set("/other/value", 42)
    handlers = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    tree = {
        "tree": "writer",
        "root": {"sequence": [{"set": {"key": "/mine/value", "value": 1}}, {"running": {}}]},
    }
    ex = api.build(tree, clock=SimClock())
    ex.tick()
    assert ex.blackboard() == {"/mine/value": 1}
    assert {sig: signal.getsignal(sig) for sig in handlers} == handlers
    ex.close()
    storage = py_trees.blackboard.Blackboard.storage
    assert storage["/other/value"] == 42 and "/mine/value" not in storage
    assert other.get("/other/value") == 42
    other.unregister()


def test_a_second_run_starts_afresh_and_initial_values_are_set() -> None:
    tree = {"tree": "reader", "root": {"check": {"key": "/count", "equals": 3}}}
    with api.build(tree, clock=SimClock(), blackboard={"/count": 3}) as ex:
        assert ex.tick() == Status.SUCCESS
    with api.build(tree, clock=SimClock()) as ex:
        assert ex.tick() == Status.FAILURE  # no value left over from the run before
        assert "not set" in ex.tree.nodes[0].behaviour.feedback_message


class Beep(Skill):
    spec = SkillSpec(name="beep", description="Succeed with a beep.", uses_drivers=False)

    def update(self) -> py_trees.common.Status:
        self.feedback_message = "beep"
        return py_trees.common.Status.SUCCESS


def test_a_given_registry() -> None:
    registry = load_registry().with_skills(Beep)
    tree: dict[str, Any] = {"tree": "beeper", "root": {"beep": {}}}
    with pytest.raises(TreeLoadError, match="unknown node kind or skill 'beep'"):
        api.load(tree)
    with api.build(tree, registry=registry, clock=SimClock()) as ex:
        assert ex.tick() == Status.SUCCESS
    with pytest.raises(RegistryError, match="claimed by"):
        registry.with_skills(type("Other", (Beep,), {"spec": Beep.spec}))


def test_run_tree_is_built_on_the_api(tmp_path: Path) -> None:
    from bookbot_bt.runner import RunOptions, run_tree

    path = tmp_path / "w.yaml"
    path.write_text(textwrap.dedent("tree: w\nroot: {wait: {seconds: 1}}\n"))
    handlers = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    result = run_tree(str(path), options=RunOptions(display="quiet", handle_signals=False))
    assert result.exit_code == 0 and result.tick_stats is not None
    assert result.tick_stats.count == result.ticks == 21
    assert set(result.as_json()["tick_ms"]) >= {"p50_ms", "p90_ms", "p99_ms", "max_ms"}
    assert {sig: signal.getsignal(sig) for sig in handlers} == handlers


class Heavy(Skill):
    spec = SkillSpec(name="heavy", description="Work 30 ms inside the tick.", uses_drivers=False)

    def update(self) -> py_trees.common.Status:
        time.sleep(0.03)
        return py_trees.common.Status.SUCCESS


def test_tick_stats_name_the_node_that_took_the_time() -> None:
    registry = load_registry().with_skills(Heavy)
    tree = {"tree": "slow", "root": {"sequence": [{"wait": {"seconds": 0.5}}, {"heavy": {}}]}}
    clock = SimClock()
    with api.build(tree, registry=registry, clock=clock) as ex:
        while ex.tick() == Status.RUNNING:
            clock.advance(0.1)
        stats = ex.tick_stats()
    assert stats.count == 6 and stats.max_ms >= 30 > stats.p50_ms
    assert stats.slowest[0][1] == "Heavy" and stats.slowest[0][0] == stats.max_ms
    assert stats.as_json()["slowest"][0]["node"] == "Heavy"  # type: ignore[index]


def test_without_a_clock_time_passes_by_itself() -> None:
    from bookbot_bt.clock import WallClock

    with api.build({"tree": "w", "root": {"wait": {"seconds": 0.05}}}) as ex:
        assert isinstance(ex.clock, WallClock)
        deadline = time.monotonic() + 30
        while ex.tick() == Status.RUNNING and time.monotonic() < deadline:
            time.sleep(0.01)
        assert ex.status == Status.SUCCESS
