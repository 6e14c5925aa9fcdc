"""Semantics that do not surprise: guard, on_halted, counts of -1, until_*, subtree remap."""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any

import py_trees
import pytest

from bookbot_bt import api
from bookbot_bt.clock import SimClock
from bookbot_bt.loader import TreeLoadError, load_document, load_tree
from bookbot_bt.runner import EXIT_TIMEOUT, RunOptions, run_tree
from tests.loader.conftest import TreeWriter

S = py_trees.common.Status
BB = py_trees.blackboard.Blackboard


def ticked(
    doc: dict[str, Any],
    ticks: int,
    *,
    before: Callable[[int], object] | None = None,
    blackboard: dict[str, Any] | None = None,
) -> tuple[str, api.Executive]:
    """The statuses of ``ticks`` ticks as letters (R, S, F, I), and the executive."""
    clock = SimClock()
    ex = api.build(doc, clock=clock, blackboard=blackboard)
    ex.setup()
    letters = ""
    for i in range(ticks):
        if before is not None:
            before(i)
        letters += ex.tick().name[0]
        clock.advance(0.1)
    return letters, ex


def halting(ex: api.Executive) -> bool:
    """Read through a call, so that narrowing does not stick across ticks."""
    return ex.halting


def node(ex: api.Executive, kind: str) -> py_trees.behaviour.Behaviour:
    return next(n.behaviour for n in ex.tree.nodes if n.spec.kind == kind)


def test_guard_halts_its_child_the_tick_the_condition_fails() -> None:
    doc = {
        "tree": "guarded",
        "root": {
            "guard": {"while": {"check": {"key": "/go", "equals": True}}, "child": {"running": {}}}
        },
    }

    def stop_at_3(i: int) -> None:
        if i == 3:
            BB.set("/go", False)

    letters, ex = ticked(doc, 4, before=stop_at_3, blackboard={"/go": True})
    assert letters == "RRRF"
    assert node(ex, "running").status == S.INVALID  # halted, its terminate() ran
    assert "Check failed: /go = False, not == True" in ex.tree.root.feedback_message
    ex.close()


def test_guard_shorthand_and_a_condition_that_takes_ticks_is_an_error() -> None:
    short = {
        "tree": "g",
        "root": {"guard": {"while": {"key": "/go", "exists": True}, "child": {"success": {}}}},
    }
    assert [n.spec.kind for n in load_document(short).nodes] == ["guard", "check", "success"]
    slow = {
        "tree": "g",
        "root": {"guard": {"while": {"wait": {"seconds": 1}}, "child": {"success": {}}}},
    }
    with pytest.raises(TreeLoadError, match="must finish in the tick it starts"):
        load_document(slow)


def test_on_halted_runs_its_hook_once_when_the_node_is_halted() -> None:
    hook = {"sequence": [{"wait": {"seconds": 0.2}}, {"set": {"key": "/parked", "value": True}}]}
    doc = {"tree": "h", "root": {"running": {"on_halted": hook}}}
    letters, ex = ticked(doc, 2)
    assert letters == "RR" and "/parked" not in ex.blackboard()
    ex.halt()
    assert halting(ex)
    clock = ex.clock
    assert isinstance(clock, SimClock)
    rounds = 0
    while halting(ex):
        ex.tick()
        clock.advance(0.1)
        rounds += 1
    assert rounds == 3 and ex.blackboard()["/parked"] is True
    assert ex.snapshot().status == "INVALID"  # the tree was not ticked while the hook ran
    ex.close()


def test_on_halted_does_not_run_when_the_node_finishes() -> None:
    doc = {
        "tree": "h",
        "root": {"wait": {"seconds": 0.1, "on_halted": {"set": {"key": "/parked", "value": 1}}}},
    }
    letters, ex = ticked(doc, 3)
    assert letters[:2] == "RS" and "/parked" not in ex.blackboard()
    ex.close()


def test_on_halted_runs_when_a_reactive_selector_preempts(write_tree: TreeWriter) -> None:
    doc = {
        "tree": "pre",
        "root": {
            "selector": [
                {"check": {"key": "/stop", "exists": True}},
                {"running": {"on_halted": {"set": {"key": "/parked", "value": True}}}},
            ]
        },
    }
    letters, ex = ticked(doc, 3, before=lambda i: i == 2 and BB.set("/stop", 1))
    assert letters == "RRS" and ex.blackboard()["/parked"] is True
    ex.close()


def test_the_runner_runs_hooks_after_a_timeout_halt(write_tree: TreeWriter) -> None:
    path = write_tree(
        "park",
        """
        tree: park
        root:
          running:
            on_halted:
              sequence: [{wait: {seconds: 1}}, {set: {key: /parked, value: true}}]
        """,
    )
    options = RunOptions(display="quiet", stream=io.StringIO(), timeout_s=2.0, rate_hz=10)
    result = run_tree(str(path), options=options)
    assert result.exit_code == EXIT_TIMEOUT
    assert result.blackboard["/parked"] is True
    assert result.clock_s == pytest.approx(3.0)


def test_retry_and_repeat_for_ever_and_zero_is_an_error() -> None:
    retry = {
        "tree": "r",
        "root": {"retry": {"attempts": -1, "child": {"check": {"key": "/ok", "exists": True}}}},
    }
    letters, ex = ticked(retry, 6, before=lambda i: i == 4 and BB.set("/ok", 1))
    assert letters == "RRRRSS"
    ex.close()
    repeat = {"tree": "p", "root": {"repeat": {"times": -1, "child": {"success": {}}}}}
    letters, ex = ticked(repeat, 50)
    assert letters == "R" * 50
    assert "success [status: 50 success" in ex.tree.root.feedback_message
    ex.close()
    for kind, setting in (("retry", "attempts"), ("repeat", "times")):
        with pytest.raises(TreeLoadError, match=f"`{setting}` must be at least 1, or -1"):
            load_document({"tree": "z", "root": {kind: {setting: 0, "child": {"success": {}}}}})


def test_until_success_and_until_failure() -> None:
    until_success = {
        "tree": "us",
        "root": {"until_success": {"child": {"check": {"key": "/n", "greater": 2}}}},
    }
    letters, ex = ticked(until_success, 5, before=lambda i: BB.set("/n", i))
    assert letters == "RRRSS"
    ex.close()
    until_failure = {
        "tree": "uf",
        "root": {"until_failure": {"child": {"check": {"key": "/n", "less": 2}}}},
    }
    letters, ex = ticked(until_failure, 4, before=lambda i: BB.set("/n", i))
    assert letters == "RRSS"  # n = 0, 1 succeed: run again; n = 2 fails: done
    ex.close()


def test_subtree_remap_gives_two_instances_their_own_keys(write_tree: TreeWriter) -> None:
    write_tree(
        "counter",
        """
        tree: counter
        parameters:
          value: {type: int, default: 0}
        root:
          sequence:
            - set: {key: /count/value, value: $value}
            - set: {key: /count/seen, value: true}
            - check: {key: /count/value, equals: $value}
        """,
    )
    path = write_tree(
        "two",
        """
        tree: two
        root:
          sequence:
            - subtree: {tree: counter, with: {value: 1}, remap: {/count: /left}}
            - subtree: {tree: counter, with: {value: 2}, remap: {/count/value: /right/n}}
        """,
    )
    tree = load_tree(str(path))
    with api.build(tree, clock=SimClock()) as ex:
        assert ex.tick() == S.SUCCESS
        assert ex.blackboard() == {
            "/left/value": 1,
            "/left/seen": True,
            "/right/n": 2,
            "/count/seen": True,
        }


def test_subtree_remap_of_a_key_the_subtree_does_not_use(write_tree: TreeWriter) -> None:
    write_tree("inner", "tree: inner\nroot: {set: {key: /a, value: 1}}\n")
    path = write_tree(
        "outer",
        "tree: outer\nroot:\n  subtree: {tree: inner, remap: {/b: /c, /a: relative}}\n",
    )
    with pytest.raises(TreeLoadError) as caught:
        load_tree(str(path))
    text = str(caught.value)
    assert "outer.yaml:3:34: subtree inner: remap of '/b', which no node of it reads" in text
    assert "(its keys: /a)" in text and "must be an absolute key" in text


def test_remap_on_a_composite_moves_the_keys_of_every_node_beneath() -> None:
    doc = {
        "tree": "moved",
        "root": {
            "sequence": {
                "remap": {"/job": "/jobs/first"},
                "children": [
                    {"set": {"key": "/job/state", "value": "done"}},
                    {"running": {"on_halted": {"set": {"key": "/job/halted", "value": True}}}},
                ],
            }
        },
    }
    with api.build(doc, clock=SimClock()) as ex:
        ex.tick()
        ex.halt()
        while halting(ex):
            ex.tick()
        assert ex.blackboard() == {"/jobs/first/state": "done", "/jobs/first/halted": True}
    with pytest.raises(TreeLoadError, match="sequence: remap of '/other', which no node"):
        load_document(
            {
                "tree": "t",
                "root": {"sequence": {"remap": {"/other": "/x"}, "children": [{"success": {}}]}},
            }
        )
