"""YAML documents with the position of every value, for `FILE:LINE:COLUMN` messages.

The file is composed into PyYAML's node graph (which keeps marks) and turned into `Node`
values: a mapping keeps its keys' nodes (for "unknown key" errors at the key) and its
values' nodes; scalars are constructed by the safe constructor (so `3` is an int).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml


@dataclass(frozen=True)
class Position:
    """1-based line and column in a file."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Node:
    """A YAML value and where it stands.

    ``kind`` is "map", "seq" or "scalar". For a map, ``items`` holds (key node, value node)
    pairs in file order; for a seq, ``items`` holds the value nodes.
    """

    kind: str
    value: Any
    pos: Position
    items: tuple[Any, ...] = field(default=())
    text: str = ""  # a scalar as written (`no` is False in YAML, but the text says "no")

    @property
    def is_map(self) -> bool:
        return self.kind == "map"

    @property
    def is_seq(self) -> bool:
        return self.kind == "seq"

    def key_names(self) -> list[str]:
        return [str(key.value) for key, _ in self.items]

    def get(self, key: str) -> Node | None:
        for key_node, value_node in self.items:
            if key_node.value == key:
                node: Node = value_node
                return node
        return None

    def key_node(self, key: str) -> Node | None:
        for key_node, _ in self.items:
            if key_node.value == key:
                node: Node = key_node
                return node
        return None

    def plain(self) -> Any:
        """The value as plain Python data (dicts, lists, scalars)."""
        if self.kind == "map":
            return {key.value: value.plain() for key, value in self.items}
        if self.kind == "seq":
            return [item.plain() for item in self.items]
        return self.value


class YamlSyntaxError(Exception):
    """Malformed YAML; carries the position of the problem."""

    def __init__(self, message: str, pos: Position) -> None:
        self.message = message
        self.pos = pos
        super().__init__(f"{pos}: {message}")


def parse(text: str, file: str) -> tuple[Node | None, list[tuple[Position, str]]]:
    """Parse one YAML document; returns (root or None when empty, duplicate-key errors).

    Raises:
        YamlSyntaxError: when the text is not valid YAML.
    """
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        problem = error.problem or "malformed YAML"
        raise YamlSyntaxError(f"malformed YAML: {problem}", Position(file, line, column)) from error
    except yaml.YAMLError as error:
        raise YamlSyntaxError(f"malformed YAML: {error}", Position(file, 1, 1)) from error
    if root is None:
        return None, []
    duplicates: list[tuple[Position, str]] = []
    return _convert(root, file, yaml.constructor.SafeConstructor(), duplicates), duplicates


def _position(node: yaml.Node, file: str) -> Position:
    return Position(file, node.start_mark.line + 1, node.start_mark.column + 1)


def _convert(
    node: yaml.Node,
    file: str,
    constructor: yaml.constructor.SafeConstructor,
    duplicates: list[tuple[Position, str]],
) -> Node:
    pos = _position(node, file)
    if isinstance(node, yaml.MappingNode):
        constructor.flatten_mapping(node)
        pairs = []
        seen: set[Any] = set()
        for key_node, value_node in node.value:
            key = _convert(key_node, file, constructor, duplicates)
            if isinstance(key.value, (dict, list)):
                duplicates.append((key.pos, "a mapping key must be a plain value"))
                continue
            if key.value in seen:
                duplicates.append((key.pos, f"duplicate key {key.value!r}"))
            seen.add(key.value)
            pairs.append((key, _convert(value_node, file, constructor, duplicates)))
        return Node("map", None, pos, tuple(pairs))
    if isinstance(node, yaml.SequenceNode):
        items = tuple(_convert(item, file, constructor, duplicates) for item in node.value)
        return Node("seq", None, pos, items)
    value = constructor.construct_object(node, deep=True)
    return Node("scalar", value, pos, text=str(node.value))
