"""`check`: every comparison, typed; one comparison per node, checked at load."""

from __future__ import annotations

from typing import Any

import py_trees
import pytest

from bookbot_bt.loader import TreeLoadError, load_document
from bookbot_bt.skills.builtin.check import Check

S = py_trees.common.Status


@pytest.fixture(autouse=True)
def clean_blackboard() -> None:
    py_trees.blackboard.Blackboard.clear()


def check(value: Any, **comparison: Any) -> py_trees.common.Status:
    if value is not None:
        py_trees.blackboard.Blackboard.set("/v", value)
    node = Check("c", {"key": "/v", **comparison})
    node.tick_once()
    return node.status


@pytest.mark.parametrize(
    ("value", "comparison", "expected"),
    [
        (2, {"equals": 2}, S.SUCCESS),
        (2, {"equals": 2.0}, S.SUCCESS),  # numbers compare as numbers
        (1, {"equals": True}, S.FAILURE),  # an int is not a bool
        (2, {"equals": "2"}, S.FAILURE),  # nor a string
        (2, {"not_equals": 3}, S.SUCCESS),
        (2, {"not_equals": 2}, S.FAILURE),
        (2, {"not_equals": "2"}, S.SUCCESS),
        (2, {"less": 3}, S.SUCCESS),
        (3, {"less": 3}, S.FAILURE),
        (3, {"less_equal": 3}, S.SUCCESS),
        (4, {"less_equal": 3.5}, S.FAILURE),
        (4, {"greater": 3}, S.SUCCESS),
        (3, {"greater": 3}, S.FAILURE),
        (3, {"greater_equal": 3}, S.SUCCESS),
        (2.5, {"greater_equal": 3}, S.FAILURE),
        ("b", {"greater": "a"}, S.SUCCESS),
        ("B1", {"in": ["A1", "B1"]}, S.SUCCESS),
        ("C1", {"in": ["A1", "B1"]}, S.FAILURE),
        (1, {"in": [True, "1"]}, S.FAILURE),
        (0, {"exists": True}, S.SUCCESS),
        (None, {"exists": True}, S.FAILURE),
        (None, {"exists": False}, S.SUCCESS),
        (0, {"exists": False}, S.FAILURE),
        (None, {"equals": 1}, S.FAILURE),  # not set
    ],
)
def test_comparisons(value: Any, comparison: dict[str, Any], expected: S) -> None:
    assert check(value, **comparison) == expected


def test_an_order_across_types_fails_and_says_so() -> None:
    py_trees.blackboard.Blackboard.set("/v", "ten")
    node = Check("c", {"key": "/v", "less": 3})
    node.tick_once()
    assert node.status == S.FAILURE
    assert "is a str: cannot compare it with number 3" in node.feedback_message


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"key": "/v"}, "give exactly one comparison"),
        ({"key": "/v", "equals": 1, "less": 2}, "got equals, less"),
        ({"key": "/v", "less": [1]}, "`less` compares numbers or strings"),
        ({"key": "/v", "in": 3}, "`in` expected list"),
        ({"key": "/v", "exists": "yes"}, "`exists` expected bool"),
    ],
)
def test_bad_comparisons_are_load_errors(body: dict[str, Any], message: str) -> None:
    with pytest.raises(TreeLoadError, match=message):
        load_document({"tree": "t", "root": {"check": body}})


def test_a_check_is_typed_against_the_writers_type() -> None:
    steps: list[dict[str, Any]] = [
        {"set": {"key": "/count", "value": 3}},
        {"check": {"key": "/count", "equals": "3"}},
    ]
    tree = {"tree": "typed", "root": {"sequence": steps}}
    with pytest.raises(TreeLoadError) as caught:
        load_document(tree)
    assert "<tree typed>:" in str(caught.value)
    assert "compares a str with /count, which is written as a number" in str(caught.value)
    steps[1] = {"check": {"key": "/count", "in": [1, 2.5, 3]}}
    assert load_document(tree).name == "typed"
