"""Tree parameters, `$p` substitution, units, subtrees with `with`, remap."""

from __future__ import annotations

import math

import py_trees
import pytest

from bookbot_bt.loader import TreeLoadError, load_tree, parse_cli_params
from tests.loader.conftest import TreeWriter

PARAMETERISED = """
tree: para
parameters:
  n: {type: int, default: 2, description: attempts}
  pause: {type: float, default: 0.5}
  word: {type: str, default: hi}
root:
  sequence:
    name: $word
    children:
      - retry: {attempts: $n, child: {log: {message: $word}}}
      - wait: {seconds: $pause}
      - wait: {seconds: 250 ms}
      - wait: {seconds: 1.5 min}
"""


def test_substitution_uses_defaults_and_given_values(write_tree: TreeWriter) -> None:
    path = write_tree("para", PARAMETERISED)
    tree = load_tree(str(path))
    retry, wait_param, wait_ms, wait_min = tree.root.children
    assert tree.root.name == "hi"
    assert retry.num_failures == 2  # type: ignore[attr-defined]
    assert wait_param.params["seconds"] == 0.5  # type: ignore[attr-defined]
    assert math.isclose(wait_ms.params["seconds"], 0.25)  # type: ignore[attr-defined]
    assert math.isclose(wait_min.params["seconds"], 90.0)  # type: ignore[attr-defined]
    tree = load_tree(str(path), {"n": 5, "word": "yo", "pause": 2})
    assert tree.root.children[0].num_failures == 5  # type: ignore[attr-defined]
    assert tree.root.children[0].children[0].params["message"] == "yo"  # type: ignore[attr-defined]
    assert tree.root.children[1].params["seconds"] == 2.0  # type: ignore[attr-defined]
    assert tree.file.values == {"n": 5, "pause": 2.0, "word": "yo"}


def test_cli_values_are_checked_against_declared_types(write_tree: TreeWriter) -> None:
    path = write_tree("para", PARAMETERISED)
    assert parse_cli_params(str(path), ["n=4", "word=12", "pause=1e-1"]) == {
        "n": 4,
        "word": "12",
        "pause": 0.1,
    }
    with pytest.raises(TreeLoadError) as caught:
        parse_cli_params(str(path), ["n=two", "bogus=1", "nope"])
    text = str(caught.value)
    assert "parameter n: expected int, got str 'two'" in text
    assert "has no parameter 'bogus'" in text and "n (int), pause (float), word (str)" in text
    assert "expected KEY=VALUE, got 'nope'" in text


def test_subtree_binds_its_own_parameters_with_with(write_tree: TreeWriter) -> None:
    write_tree(
        "child",
        """
        tree: child
        parameters:
          seconds: {type: float}
          label: {type: str, default: Child}
        root:
          sequence:
            name: $label
            children: [{wait: {seconds: $seconds}}]
        """,
    )
    parent = write_tree(
        "parent",
        """
        tree: parent
        parameters:
          t: {type: float, default: 3}
        root:
          sequence:
            - subtree: {tree: child, with: {seconds: $t}}
            - subtree: {tree: child, name: Renamed, with: {seconds: 1, label: Other}}
        """,
    )
    tree = load_tree(str(parent))
    first, second = tree.root.children
    assert first.name == "Child" and first.children[0].params["seconds"] == 3.0  # type: ignore[attr-defined]
    assert second.name == "Renamed" and second.children[0].params["seconds"] == 1.0  # type: ignore[attr-defined]
    assert [n.spec.origin.endswith("child.yaml") for n in tree.nodes] == [
        False,
        True,
        True,
        True,
        True,
    ]


def test_remap_points_a_declared_key_elsewhere(write_tree: TreeWriter) -> None:
    path = write_tree(
        "remapped",
        """
        tree: remapped
        root:
          sequence:
            - set: {key: /target/book, value: 7, remap: {/target/book: /other/book}}
            - check: {key: /other/book, equals: 7}
        """,
    )
    tree = load_tree(str(path))
    py_trees.blackboard.Blackboard.clear()
    tree.root.tick_once()
    assert tree.root.status == py_trees.common.Status.SUCCESS
    assert py_trees.blackboard.Blackboard.storage.get("/other/book") == 7
    assert "/target/book" not in py_trees.blackboard.Blackboard.storage
