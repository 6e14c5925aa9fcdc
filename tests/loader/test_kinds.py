"""Every node kind of TREES.md builds the py_trees class it names."""

from __future__ import annotations

import py_trees
import pytest

from bookbot_bt.halting import OnHalted
from bookbot_bt.loader import load_tree
from bookbot_bt.loader.decorators import ClockTimeout, Guard, Retry, UntilFailure
from bookbot_bt.skills.builtin.success import Success
from tests.loader.conftest import TreeWriter


def test_every_kind_builds_its_class(write_tree: TreeWriter) -> None:
    path = write_tree(
        "kinds",
        """
        tree: kinds
        root:
          sequence:
            name: All kinds
            children:
              - selector: [{success: {}}]
              - fallback: {memory: true, children: [{success: {}}]}
              - parallel: {policy: one, children: [{success: {}}, {running: {}}]}
              - retry: {attempts: 3, child: {success: {}}}
              - timeout: {seconds: 2.5, child: {success: {}}}
              - repeat: {times: 2, child: {success: {}}}
              - invert: {child: {failure: {}}}
              - force_success: {child: {failure: {}}}
              - force_failure: {child: {success: {}}}
              - sequence: [{success: }]
              - until_success: {child: {success: {}}}
              - until_failure: {child: {failure: {}}}
              - guard: {while: {check: {key: /go, exists: false}}, child: {success: {}}}
              - success: {on_halted: {log: {message: parked}}}
        """,
    )
    tree = load_tree(str(path))
    root = tree.root
    assert isinstance(root, py_trees.composites.Sequence)
    assert root.name == "All kinds" and root.memory is True
    kinds = [type(child) for child in root.children]
    assert kinds == [
        py_trees.composites.Selector,
        py_trees.composites.Selector,
        py_trees.composites.Parallel,
        Retry,
        ClockTimeout,
        py_trees.decorators.Repeat,
        py_trees.decorators.Inverter,
        py_trees.decorators.FailureIsSuccess,
        py_trees.decorators.SuccessIsFailure,
        py_trees.composites.Sequence,
        Retry,
        UntilFailure,
        Guard,
        OnHalted,
    ]
    selector, fallback, parallel, retry, timeout, repeat = root.children[:6]
    assert selector.memory is False and fallback.memory is True  # type: ignore[attr-defined]
    assert isinstance(parallel.policy, py_trees.common.ParallelPolicy.SuccessOnOne)  # type: ignore[attr-defined]
    assert retry.num_failures == 3  # type: ignore[attr-defined]
    assert timeout.duration_s == 2.5  # type: ignore[attr-defined]
    assert repeat.num_success == 2  # type: ignore[attr-defined]
    assert isinstance(root.children[9].children[0], Success)
    assert root.children[10].num_failures == -1  # type: ignore[attr-defined]
    assert isinstance(root.children[-1].decorated, Success)  # type: ignore[attr-defined]


def test_default_names_are_readable_and_ids_are_paths(write_tree: TreeWriter) -> None:
    path = write_tree(
        "names",
        """
        tree: names
        root:
          sequence: [{force_success: {child: {success: {}}}}, {wait: {seconds: 1}}]
        """,
    )
    tree = load_tree(str(path))
    assert [(n.id, n.behaviour.name, n.parent) for n in tree.nodes] == [
        ("0", "Sequence", None),
        ("0.0", "Force success", "0"),
        ("0.0.0", "Success", "0.0"),
        ("0.1", "Wait", "0"),
    ]


def test_ticking_a_loaded_tree_follows_py_trees_semantics(write_tree: TreeWriter) -> None:
    path = write_tree(
        "semantics",
        """
        tree: semantics
        root:
          selector:
            - invert: {child: {success: {}}}
            - sequence: [{force_success: {child: {failure: {}}}}, {running: {}}]
        """,
    )
    tree = load_tree(str(path))
    tree.root.tick_once()
    first, second = tree.root.children
    assert first.status == py_trees.common.Status.FAILURE
    assert second.status == py_trees.common.Status.RUNNING
    assert tree.root.status == py_trees.common.Status.RUNNING


@pytest.mark.parametrize(
    ("policy", "expected"),
    [("all", py_trees.common.Status.RUNNING), ("one", py_trees.common.Status.SUCCESS)],
)
def test_parallel_policies(
    write_tree: TreeWriter, policy: str, expected: py_trees.common.Status
) -> None:
    path = write_tree(
        "par",
        f"""
        tree: par
        root:
          parallel: {{policy: {policy}, children: [{{success: {{}}}}, {{running: {{}}}}]}}
        """,
    )
    tree = load_tree(str(path))
    tree.root.tick_once()
    assert tree.root.status == expected
