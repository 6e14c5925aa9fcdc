"""A JSON Schema of the tree format (TREES.md), generated from the skill registry."""

from __future__ import annotations

from typing import Any

from bookbot_bt.registry import Registry
from bookbot_bt.skills.spec import Param

NODE = {"$ref": "#/$defs/node"}
#: `remap` of a composite, decorator or subtree: keys of the nodes beneath -> keys.
KEY_REMAP = {
    "type": "object",
    "propertyNames": {"pattern": "^/"},
    "additionalProperties": {"type": "string", "pattern": "^/"},
}
REFERENCE = {"type": "string", "pattern": r"^\$[A-Za-z_][A-Za-z0-9_]*$"}
QUANTITY = {
    "type": "string",
    "pattern": r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*[A-Za-z/]+\s*$",
}
JSON_TYPES = {
    "bool": "boolean",
    "int": "integer",
    "float": "number",
    "str": "string",
    "list": "array",
}


def _value(param: Param) -> dict[str, Any]:
    if param.type_name == "any":
        return {"description": param.description}
    schema: dict[str, Any] = {"type": JSON_TYPES[param.type_name]}
    if param.low is not None:
        schema["minimum"] = param.low
    if param.high is not None:
        schema["maximum"] = param.high
    if param.choices:
        schema["enum"] = list(param.choices)
    alternatives = [schema, REFERENCE]
    if param.unit and param.type_name in ("int", "float"):
        alternatives.append(QUANTITY)
    return {"anyOf": alternatives, "description": _describe(param)}


def _describe(param: Param) -> str:
    unit = f" [{param.unit}]" if param.unit else ""
    return f"{param.description}{unit}"


def _node_kind(kind: str, body: dict[str, Any]) -> dict[str, Any]:
    return {
        "type": "object",
        "properties": {kind: body},
        "required": [kind],
        "additionalProperties": False,
    }


def _composite(extra: dict[str, Any]) -> dict[str, Any]:
    children = {"type": "array", "items": NODE, "minItems": 1}
    return {
        "anyOf": [
            children,
            {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "children": children,
                    "on_halted": NODE,
                    "remap": KEY_REMAP,
                    **extra,
                },
                "required": ["children"],
                "additionalProperties": False,
            },
        ]
    }


def _decorator(setting: str | None, setting_schema: dict[str, Any]) -> dict[str, Any]:
    properties: dict[str, Any] = {
        "name": {"type": "string"},
        "child": NODE,
        "on_halted": NODE,
        "remap": KEY_REMAP,
    }
    required = ["child"]
    if setting is not None:
        properties[setting] = setting_schema
        required.append(setting)
    return {
        "type": "object",
        "properties": properties,
        "required": required,
        "additionalProperties": False,
    }


def tree_schema(registry: Registry) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a tree file."""
    memory = {"memory": {"anyOf": [{"type": "boolean"}, REFERENCE]}}
    count = {
        "anyOf": [{"type": "integer", "minimum": 1}, {"const": -1}, REFERENCE],
        "description": "a count, -1 for ever",
    }
    seconds = {"anyOf": [{"type": "number", "minimum": 0}, REFERENCE, QUANTITY]}
    kinds: list[dict[str, Any]] = [
        _node_kind("sequence", _composite(memory)),
        _node_kind("selector", _composite(memory)),
        _node_kind("fallback", _composite(memory)),
        _node_kind("parallel", _composite({"policy": {"enum": ["all", "one"]}})),
        _node_kind("retry", _decorator("attempts", count)),
        _node_kind("timeout", _decorator("seconds", seconds)),
        _node_kind("repeat", _decorator("times", count)),
        _node_kind("invert", _decorator(None, {})),
        _node_kind("force_success", _decorator(None, {})),
        _node_kind("force_failure", _decorator(None, {})),
        _node_kind("until_success", _decorator(None, {})),
        _node_kind("until_failure", _decorator(None, {})),
        _node_kind(
            "guard",
            {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "while": {"anyOf": [NODE, {"type": "object", "required": ["key"]}]},
                    "child": NODE,
                    "on_halted": NODE,
                    "remap": KEY_REMAP,
                },
                "required": ["while", "child"],
                "additionalProperties": False,
            },
        ),
        _node_kind(
            "subtree",
            {
                "type": "object",
                "properties": {
                    "tree": {"type": "string"},
                    "name": {"type": "string"},
                    "with": {"type": "object"},
                    "remap": KEY_REMAP,
                    "on_halted": NODE,
                },
                "required": ["tree"],
                "additionalProperties": False,
            },
        ),
    ]
    for spec in registry.specs():
        properties: dict[str, Any] = {
            "name": {"type": "string"},
            "on_halted": NODE,
            "remap": {
                "type": "object",
                "propertyNames": {"enum": list(spec.keys)} if spec.keys else {"not": {}},
                "additionalProperties": {"type": "string", "pattern": "^/"},
            },
        }
        properties.update({name: _value(param) for name, param in spec.params.items()})
        required = [name for name, param in spec.params.items() if param.required]
        body: dict[str, Any] = {
            "type": "object",
            "description": spec.description,
            "properties": properties,
            "additionalProperties": False,
        }
        if required:
            body["required"] = required
        else:
            body = {"anyOf": [body, {"type": "null"}], "description": spec.description}
        kinds.append(_node_kind(spec.name, body))
    parameter = {
        "type": "object",
        "properties": {
            "type": {"enum": ["bool", "int", "float", "str", "list", "any"]},
            "default": {},
            "description": {"type": "string"},
            "unit": {"type": "string"},
            "low": {"type": "number"},
            "high": {"type": "number"},
            "choices": {"type": "array", "items": {"type": "string"}},
        },
        "required": ["type"],
        "additionalProperties": False,
    }
    given_key = {
        "type": "object",
        "description": "a key the tree reads that its caller writes",
        "properties": {
            "type": {"enum": ["bool", "int", "float", "str", "list", "any"]},
            "description": {"type": "string", "minLength": 1},
        },
        "required": ["description"],
        "additionalProperties": False,
    }
    blackboard = {
        "type": ["object", "null"],
        "description": "the blackboard keys the tree reads that its caller writes",
        "propertyNames": {"pattern": "^/[^/]+(/[^/]+)*$"},
        "additionalProperties": given_key,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "bookbot_bt behaviour tree",
        "type": "object",
        "properties": {
            "tree": {"type": "string"},
            "description": {"type": "string"},
            "parameters": {"type": ["object", "null"], "additionalProperties": parameter},
            "blackboard": blackboard,
            "root": NODE,
        },
        "required": ["tree", "root"],
        "additionalProperties": False,
        "$defs": {"node": {"oneOf": kinds}},
    }
