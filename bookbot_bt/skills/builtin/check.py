"""`check`: compare a blackboard value; SUCCESS when the comparison holds, else FAILURE.

One comparison per node: ``equals``, ``not_equals``, ``less``, ``less_equal``, ``greater``,
``greater_equal``, ``in`` (a list of values) or ``exists`` (true or false). Comparisons are
typed: an int is never equal to a bool or a string, ints and floats compare as numbers, and
an order between values of different types is a FAILURE that says so, never a guess.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping
from typing import Any

import py_trees

from bookbot_bt.skills.builtin.keyed import KeyedSkill
from bookbot_bt.skills.spec import Param, SkillSpec

ORDERS: dict[str, Callable[[Any, Any], bool]] = {
    "less": operator.lt,
    "less_equal": operator.le,
    "greater": operator.gt,
    "greater_equal": operator.ge,
}
OPERATORS = ("equals", "not_equals", *ORDERS, "in", "exists")
SYMBOLS = {
    "equals": "==",
    "not_equals": "!=",
    "less": "<",
    "less_equal": "<=",
    "greater": ">",
    "greater_equal": ">=",
    "in": "in",
}


def kind_of(value: Any) -> str:
    """The family a value compares within: number, bool, str, list, mapping, null, other."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "str"
    if isinstance(value, (list, tuple)):
        return "list"
    if isinstance(value, Mapping):
        return "mapping"
    return "null" if value is None else "other"


def typed_equal(value: Any, expected: Any) -> bool:
    """Equality within one family (1 == 1.0, but 1 != True and 1 != "1")."""
    kinds = {kind_of(value), kind_of(expected)}
    return (len(kinds) == 1 or "other" in kinds) and bool(value == expected)


class Check(KeyedSkill):
    """SUCCESS when the value under ``key`` satisfies the one comparison given."""

    spec = SkillSpec(
        name="check",
        description="Compare a blackboard value (one comparison); succeed when it holds.",
        params={
            "key": Param(str, description="absolute blackboard key"),
            "equals": Param(object, None, description="succeed when the value equals this"),
            "not_equals": Param(object, None, description="succeed when it differs from this"),
            "less": Param(object, None, description="succeed when value < this (number, str)"),
            "less_equal": Param(object, None, description="succeed when value <= this"),
            "greater": Param(object, None, description="succeed when value > this"),
            "greater_equal": Param(object, None, description="succeed when value >= this"),
            "in": Param(list, None, description="succeed when the value is one of these"),
            "exists": Param(bool, None, description="succeed when the key is (true) or is not set"),
        },
        uses_drivers=False,
        key_params=("key",),
        instant=True,
    )

    def __init__(
        self,
        name: str,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name, params, remap)
        given = [op for op in OPERATORS if op in (params or {})]
        self.operator = given[0] if given else "exists"
        self.expected: Any = (params or {}).get(self.operator, True)

    @classmethod
    def check_params(cls, given: Mapping[str, Any]) -> list[str]:
        ops = [op for op in OPERATORS if op in given]
        if len(ops) != 1:
            got = ", ".join(ops) if ops else "none"
            return [f"give exactly one comparison of {', '.join(OPERATORS)}; got {got}"]
        op, expected = ops[0], given[ops[0]]
        if op in ORDERS and kind_of(expected) not in ("number", "str"):
            return [f"`{op}` compares numbers or strings, got {kind_of(expected)} {expected!r}"]
        return []

    def update(self) -> py_trees.common.Status:
        exists = bool(self.blackboard.exists(self.key))
        if self.operator == "exists":
            holds = exists == bool(self.expected)
            self.feedback_message = f"{self.key} is {'set' if exists else 'not set'}"
            return _status(holds)
        if not exists:
            self.feedback_message = f"{self.key} is not set"
            return py_trees.common.Status.FAILURE
        value = self.blackboard.get(self.key)
        holds, why = self._compare(value)
        wanted = f"{SYMBOLS[self.operator]} {self.expected!r}"
        self.feedback_message = why or (
            f"{self.key} = {value!r} ({wanted})"
            if holds
            else f"{self.key} = {value!r}, not {wanted}"
        )
        return _status(holds)

    def _compare(self, value: Any) -> tuple[bool, str]:
        op, expected = self.operator, self.expected
        if op == "equals":
            return typed_equal(value, expected), ""
        if op == "not_equals":
            return not typed_equal(value, expected), ""
        if op == "in":
            return any(typed_equal(value, item) for item in expected), ""
        if kind_of(value) != kind_of(expected):
            return False, (
                f"{self.key} = {value!r} is a {kind_of(value)}: cannot compare it with "
                f"{kind_of(expected)} {expected!r}"
            )
        return bool(ORDERS[op](value, expected)), ""


def _status(holds: bool) -> py_trees.common.Status:
    return py_trees.common.Status.SUCCESS if holds else py_trees.common.Status.FAILURE
