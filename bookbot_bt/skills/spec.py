"""How a skill declares itself: its name, parameters and blackboard keys.

A skill class carries a `SkillSpec` as its ``spec`` class attribute, next to the class;
`bookbot_bt.registry` discovers the classes of this package and indexes them by name.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

#: The parameter types a tree file can give; ``object`` accepts any YAML value.
PARAM_TYPES: dict[type, str] = {
    bool: "bool",
    int: "int",
    float: "float",
    str: "str",
    list: "list",
    object: "any",
}


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: Keys of a node's body that are the loader's, not a skill's parameters.
RESERVED_PARAMS = ("name", "remap", "on_halted")

#: The default of a parameter that every node must give.
REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Param:
    """One typed skill parameter.

    Attributes:
        type: bool, int, float, str, list or object (any YAML value).
        default: the value when the tree gives none; REQUIRED when it must give one.
        unit: SI unit of the value ("m", "s", "rad", "m/s", ...), "" when unitless.
        low, high: the allowed closed range (numbers only), None for unbounded.
        choices: the allowed values (strings only), empty for any.
        description: one line for `bookbot skills`.
    """

    type: type
    default: Any = REQUIRED
    unit: str = ""
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    description: str = ""

    def __post_init__(self) -> None:
        if self.type not in PARAM_TYPES:
            raise TypeError(f"unsupported parameter type {self.type!r}")

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    @property
    def type_name(self) -> str:
        return PARAM_TYPES[self.type]

    def check(self, value: Any) -> tuple[Any, str]:
        """Coerce ``value`` to this parameter's type; returns (value, error or "")."""
        if self.type is object:
            return value, ""
        if self.type is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if self.type is bool and not isinstance(value, bool):
            return value, f"expected bool, got {_yaml_type(value)} {value!r}"
        if self.type is int and (isinstance(value, bool) or not isinstance(value, int)):
            return value, f"expected int, got {_yaml_type(value)} {value!r}"
        if not isinstance(value, self.type):
            return value, f"expected {self.type_name}, got {_yaml_type(value)} {value!r}"
        if isinstance(value, float) and not math.isfinite(value):
            return value, f"expected a finite number, got {value!r}"
        unit = f" {self.unit}" if self.unit else ""
        if not isinstance(value, (int, float)):
            return value, self._check_choice(value)
        if self.low is not None and value < self.low:
            return value, f"{value!r}{unit} is below the allowed minimum {self.low:g}{unit}"
        if self.high is not None and value > self.high:
            return value, f"{value!r}{unit} is above the allowed maximum {self.high:g}{unit}"
        return value, self._check_choice(value)

    def _check_choice(self, value: Any) -> str:
        if self.choices and value not in self.choices:
            return f"{value!r} is not one of {', '.join(self.choices)}"
        return ""


def _yaml_type(value: Any) -> str:
    names = {bool: "bool", int: "int", float: "float", str: "str", list: "list", dict: "mapping"}
    return names.get(type(value), type(value).__name__ if value is not None else "null")


@dataclass(frozen=True)
class SkillSpec:
    """Everything the loader, `bookbot skills` and the schema know of a skill.

    Attributes:
        name: the node kind in tree files (snake_case).
        description: one line.
        params: parameter name -> Param.
        reads, writes: absolute blackboard key -> what it holds.
        uses_robot: the skill needs the kinematic model (the runner then loads it).
        uses_drivers: the skill talks to devices (False for the builtins; a tree of only
            such skills runs without building any driver).
        key_params: parameters whose value is a blackboard key the skill uses (``set``'s
            ``key``); such keys can be remapped like declared ones.
        instant: the skill finishes in the tick it starts (never RUNNING from one tick to
            the next); conditions and bookkeeping are, anything that moves is not. The
            linter and `guard` conditions rely on it.
        outcomes: what it can end with, a subset of ("success", "failure"); empty for a
            skill that runs until halted.
        types: absolute key -> the type of the value the skill writes there (bool, int,
            float, str, list), where known; `check` comparisons are checked against it.
    """

    name: str
    description: str
    params: Mapping[str, Param] = field(default_factory=dict)
    reads: Mapping[str, str] = field(default_factory=dict)
    writes: Mapping[str, str] = field(default_factory=dict)
    uses_robot: bool = False
    uses_drivers: bool = True
    key_params: tuple[str, ...] = ()
    instant: bool = False
    outcomes: tuple[str, ...] = ("success", "failure")
    types: Mapping[str, type] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for key in (*self.reads, *self.writes):
            if not key.startswith("/"):
                raise ValueError(f"skill {self.name}: blackboard key {key!r} must be absolute")
        for pname in self.params:
            if pname in RESERVED_PARAMS:
                raise ValueError(f"skill {self.name}: parameter name {pname!r} is reserved")
        for outcome in self.outcomes:
            if outcome not in ("success", "failure"):
                raise ValueError(f"skill {self.name}: outcome {outcome!r} is not success/failure")
        for key, value_type in self.types.items():
            if key not in self.writes or value_type not in PARAM_TYPES:
                raise ValueError(f"skill {self.name}: types[{key!r}] names no written key or type")

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys((*self.reads, *self.writes)))
