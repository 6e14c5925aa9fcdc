"""Tree parameters: declarations, `$p` substitution, and checking values against a `Param`."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from bookbot_bt.loader.problems import Problem
from bookbot_bt.loader.spec import TreeParam, Unbound
from bookbot_bt.loader.units import parse_quantity
from bookbot_bt.loader.yamlpos import Node
from bookbot_bt.registry import closest_names
from bookbot_bt.skills.spec import PARAM_TYPES, REQUIRED, Param

REFERENCE = re.compile(r"^\$([A-Za-z_][A-Za-z0-9_]*)$")
TYPE_NAMES = {name: python_type for python_type, name in PARAM_TYPES.items()}
DECL_KEYS = ("type", "default", "description", "unit", "low", "high", "choices")


def parse_declarations(node: Node | None, problems: list[Problem]) -> dict[str, TreeParam]:
    """The ``parameters:`` mapping of a tree file."""
    declared: dict[str, TreeParam] = {}
    if node is None or (node.kind == "scalar" and node.value is None):
        return declared
    if not node.is_map:
        problems.append(Problem(node.pos, "`parameters` must be a mapping of name: {type, ...}"))
        return declared
    for key, body in node.items:
        name = str(key.value)
        if not REFERENCE.match(f"${name}"):
            problems.append(Problem(key.pos, f"parameter name {name!r} is not an identifier"))
            continue
        if not body.is_map:
            problems.append(Problem(body.pos, f"parameter {name}: expected {{type: ..., ...}}"))
            continue
        fields = body.plain()
        for unknown in sorted(set(fields) - set(DECL_KEYS)):
            where = body.key_node(unknown)
            problems.append(
                Problem(
                    where.pos if where else body.pos,
                    f"parameter {name}: unknown key {unknown!r} (expected {', '.join(DECL_KEYS)})",
                )
            )
        type_name = fields.get("type")
        if type_name not in TYPE_NAMES:
            where = body.get("type") or body
            problems.append(
                Problem(
                    where.pos,
                    f"parameter {name}: type must be one of {', '.join(TYPE_NAMES)}, "
                    f"got {type_name!r}",
                )
            )
            continue
        bad_bound = next(
            (
                bound
                for bound in ("low", "high")
                if fields.get(bound) is not None
                and (isinstance(fields[bound], bool) or not isinstance(fields[bound], (int, float)))
            ),
            None,
        )
        if bad_bound is not None:  # a bound compared with a number must be one
            where = body.get(bad_bound) or body
            message = f"parameter {name}: {bad_bound} must be a number, got {fields[bad_bound]!r}"
            problems.append(Problem(where.pos, message))
            continue
        try:
            param = Param(
                TYPE_NAMES[type_name],
                default=fields.get("default", REQUIRED),
                unit=str(fields.get("unit", "")),
                low=fields.get("low"),
                high=fields.get("high"),
                choices=tuple(fields.get("choices", ())),
                description=str(fields.get("description", "")),
            )
        except (TypeError, ValueError) as exc:
            problems.append(Problem(body.pos, f"parameter {name}: {exc}"))
            continue
        if not param.required:
            _, default_error = check_value(param.default, param)
            if default_error:
                where = body.get("default") or body
                problems.append(Problem(where.pos, f"parameter {name}: default {default_error}"))
                continue
        declared[name] = TreeParam(name, param, key.pos)
    return declared


def check_value(value: Any, param: Param) -> tuple[Any, str]:
    """Coerce and check a concrete value (quantities with units are converted)."""
    if isinstance(value, Unbound):
        return value, _compatible(value, param)
    if isinstance(value, str) and param.type in (float, int) and param.unit:
        converted, error = parse_quantity(value, param.unit)
        if error:
            return value, error
        if converted is not None:
            value = converted if param.type is float else round(converted)
    return param.check(value)


def _compatible(value: Unbound, param: Param) -> str:
    given, wanted = value.param.type, param.type
    if wanted is object or given is object or given is wanted or (wanted is float and given is int):
        return ""
    return f"${value.name} is a {value.param.type_name}, expected {param.type_name}"


def substitute(node: Node, scope: Mapping[str, Any], problems: list[Problem]) -> Any:
    """The plain value of ``node`` with every `$p` replaced from ``scope``."""
    if node.is_map:
        return {key.value: substitute(value, scope, problems) for key, value in node.items}
    if node.is_seq:
        return [substitute(item, scope, problems) for item in node.items]
    if isinstance(node.value, str):
        match = REFERENCE.match(node.value)
        if match:
            name = match.group(1)
            if name not in scope:
                hint = closest_names(name, list(scope))
                known = ", ".join(f"${known}" for known in scope) or "none"
                suggestion = f"; did you mean ${hint[0]}?" if hint else ""
                problems.append(
                    Problem(node.pos, f"no tree parameter ${name} (declared: {known}){suggestion}")
                )
                return Unbound(name, Param(object))
            return scope[name]
    return node.value


def parse_cli_value(text: str, param: Param) -> tuple[Any, str]:
    """A value given as ``--param KEY=VALUE`` (YAML syntax, strings as they are)."""
    import yaml

    if param.type is str:
        return param.check(text)
    for number_type in (int, float) if param.type in (int, float) else ():
        try:
            return check_value(number_type(text), param)
        except ValueError:
            continue
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    return check_value(value, param)
