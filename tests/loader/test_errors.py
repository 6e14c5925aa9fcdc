"""Every loader error is reported at once, each with FILE:LINE:COLUMN."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bookbot_bt.loader import TreeLoadError, check_tree, load_tree
from tests.loader.conftest import TreeWriter


def problems_of(path: Path) -> list[str]:
    with pytest.raises(TreeLoadError) as caught:
        load_tree(str(path))
    return [str(problem) for problem in caught.value.problems]


def test_every_problem_is_reported_with_its_position(write_tree: TreeWriter) -> None:
    path = write_tree(
        "broken",
        """
        tree: broken
        parameters:
          n: {type: int, default: 2}
        root:
          sequence:
            children:
              - sucess: {}
              - wait: {secnds: 1}
              - wait: {seconds: soon}
              - retry: {attempts: $m, child: {success: {}}}
              - log: {}
              - wait: {seconds: 2 kg}
              - success: {}
                failure: {}
              - timeout: {seconds: -1, child: {success: {}}}
              - subtree: {tree: no_such_tree}
        """,
    )
    found = problems_of(path)
    file = str(path)
    expected = [
        (7, 9, "unknown node kind or skill 'sucess' (did you mean success"),
        (8, 16, "wait: unknown key 'secnds' (did you mean seconds?)"),
        (9, 25, "wait: `seconds` expected float, got str 'soon'"),
        (10, 27, "no tree parameter $m (declared: $n)"),
        (11, 9, "log: missing required parameter `message`"),
        (12, 25, "wrong unit: 'kg' is a mass, this parameter is a time in s"),
        (13, 9, "a node has exactly one kind, this one has 2: success, failure"),
        (15, 28, "timeout: `seconds` -1.0 s is below the allowed minimum 0 s"),
        (16, 25, "subtree: no tree 'no_such_tree'"),
    ]
    assert len(found) == len(expected), "\n".join(found)
    for text, (line, column, message) in zip(found, expected, strict=True):
        assert text.startswith(f"{file}:{line}:{column}: "), text
        assert message in text, text


def test_malformed_yaml_names_the_place(write_tree: TreeWriter) -> None:
    path = write_tree("bad_yaml", "tree: bad_yaml\nroot:\n  sequence: [success: {}\n")
    (problem,) = problems_of(path)
    assert re.match(rf"{re.escape(str(path))}:\d+:\d+: malformed YAML", problem)


def test_file_level_problems(write_tree: TreeWriter) -> None:
    path = write_tree(
        "top",
        """
        tree: other_name
        rooot: {success: {}}
        parameters:
          x: {type: integer}
          y: {type: int, default: nope}
          z: {type: int, dflt: 3}
        """,
    )
    found = "\n".join(problems_of(path))
    assert ":2:1: unknown top-level key 'rooot' (did you mean root?)" in found
    assert ":1:7: `tree: other_name` must equal the file's stem 'top'" in found
    assert ":4:13: parameter x: type must be one of" in found
    assert ":5:27: parameter y: default expected int, got str 'nope'" in found
    assert ":6:18: parameter z: unknown key 'dflt'" in found
    assert "missing `root`" in found


def test_duplicate_keys_are_errors(write_tree: TreeWriter) -> None:
    path = write_tree(
        "dup",
        """
        tree: dup
        root:
          wait: {seconds: 1, seconds: 2}
        """,
    )
    assert any(":3:22: duplicate key 'seconds'" in p for p in problems_of(path))


def test_errors_in_a_subtree_name_the_subtree_file(write_tree: TreeWriter) -> None:
    child = write_tree(
        "child",
        """
        tree: child
        parameters:
          s: {type: float}
        root:
          wait: {seconds: $s, extra: 1}
        """,
    )
    parent = write_tree(
        "parent",
        """
        tree: parent
        root:
          sequence:
            - subtree: {tree: child, with: {s: 1, q: 2}}
            - subtree: {tree: child, with: {s: fast}}
        """,
    )
    found = problems_of(parent)
    assert any(p.startswith(f"{child}:5:23: wait: unknown key 'extra'") for p in found), found
    assert any(p.startswith(f"{parent}:4:36: tree child has no parameter 'q'") for p in found)
    assert any(
        p.startswith(f"{parent}:5:36: parameter s: expected float, got str 'fast'") for p in found
    )


def test_subtree_cycles_are_caught_and_named(write_tree: TreeWriter) -> None:
    write_tree("a", "tree: a\nroot:\n  subtree: {tree: b}\n")
    write_tree("b", "tree: b\nroot:\n  sequence: [{subtree: {tree: c}}]\n")
    c = write_tree("c", "tree: c\nroot:\n  subtree: {tree: a}\n")
    with pytest.raises(TreeLoadError) as caught:
        check_tree(str(c.parent / "a.yaml"))
    (problem,) = caught.value.problems
    assert str(problem).startswith(f"{c}:3:19: subtree cycle: a -> b -> c -> a")


def test_required_tree_parameter_needs_a_value_to_run(write_tree: TreeWriter) -> None:
    path = write_tree(
        "needs",
        """
        tree: needs
        parameters:
          s: {type: float, description: seconds}
        root:
          wait: {seconds: $s}
        """,
    )
    assert check_tree(str(path)).name == "needs"  # validation may leave it unbound
    found = problems_of(path)
    assert any("parameter 's' needs a value" in p for p in found)


def test_unbound_parameter_type_is_checked_against_the_skill(write_tree: TreeWriter) -> None:
    path = write_tree(
        "typed",
        """
        tree: typed
        parameters:
          s: {type: str}
        root:
          wait: {seconds: $s}
        """,
    )
    with pytest.raises(TreeLoadError) as caught:
        check_tree(str(path))
    assert "wait: `seconds` $s is a str, expected float" in str(caught.value)


def test_unknown_tree_names_the_closest(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "fetch_it.yaml").write_text("tree: fetch_it\nroot: {success: {}}\n")
    monkeypatch.setenv("BOOKBOT_TREES", str(tmp_path))
    with pytest.raises(TreeLoadError) as caught:
        load_tree("fetch_itt")
    assert "no such tree (did you mean fetch_it," in str(caught.value)
