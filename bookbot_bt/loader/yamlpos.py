"""YAML documents with the position of every value, for `FILE:LINE:COLUMN` messages.

The file is composed into PyYAML's node graph (which keeps marks) and turned into `Node`
values: a mapping keeps its keys' nodes (for "unknown key" errors at the key) and its
values' nodes; scalars are constructed by the safe constructor (so `3` is an int).

Before composing, `check_limits` walks the event stream once, without building anything,
and refuses a document that is too big (`MAX_TREE_BYTES`), nests too deep
(`MAX_YAML_DEPTH`) or expands to too many values once aliases are followed
(`MAX_YAML_VALUES`: a few hundred bytes of nested aliases can stand for billions). Each
breach is a `YamlSyntaxError` at the line where it happens, naming the limit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml

#: The largest tree file read (bytes); the shipped trees are a few kB.
MAX_TREE_BYTES = 256 * 1024
#: The deepest nesting of mappings and sequences (a decorator takes two levels).
MAX_YAML_DEPTH = 64
#: The most values (scalars, mappings, sequences) a file may stand for, aliases expanded.
MAX_YAML_VALUES = 20_000
_EventLoader: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # LibYAML when present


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
        YamlSyntaxError: when the text is not valid YAML or breaks a limit (see the module).
    """
    check_limits(text, file)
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


def not_utf8(error: UnicodeDecodeError) -> str:
    """A file that is not UTF-8 text, in words (the offset of the first bad byte)."""
    bad = error.object[error.start : error.start + 1]
    return f"not UTF-8 text: byte 0x{bad.hex()} at offset {error.start}"


def check_limits(text: str, file: str) -> None:
    """Refuse a document over `MAX_TREE_BYTES`, `MAX_YAML_DEPTH` or `MAX_YAML_VALUES`.

    Raises:
        YamlSyntaxError: at the line of the breach, naming the limit.
    """
    size = len(text.encode("utf-8", "surrogateescape"))
    if size > MAX_TREE_BYTES:
        message = f"the file is {size} bytes, over the limit of {MAX_TREE_BYTES} bytes"
        raise YamlSyntaxError(message, Position(file, 1, 1))
    sizes: dict[str, int] = {}  # anchor -> values its node stands for
    open_nodes: list[tuple[str | None, int]] = []  # (anchor, values counted when opened)
    total = 0
    try:
        for event in yaml.parse(text, Loader=_EventLoader):
            mark = event.start_mark
            where = Position(file, mark.line + 1, mark.column + 1) if mark else Position(file, 1, 1)
            if isinstance(event, yaml.AliasEvent):
                total += sizes.get(str(event.anchor), 1)
            elif isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                total += 1
                open_nodes.append((event.anchor, total))
                if len(open_nodes) > MAX_YAML_DEPTH:
                    raise YamlSyntaxError(
                        f"nested deeper than the limit of {MAX_YAML_DEPTH} levels", where
                    )
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                anchor, before = open_nodes.pop()
                if anchor is not None:
                    sizes[anchor] = total - before + 1
            elif isinstance(event, yaml.ScalarEvent):
                total += 1
                if event.anchor is not None:
                    sizes[event.anchor] = 1
            if total > MAX_YAML_VALUES:
                raise YamlSyntaxError(
                    f"stands for more than {MAX_YAML_VALUES} values (aliases expanded), "
                    "over the limit",
                    where,
                )
    except yaml.YAMLError:
        return  # malformed: composing reports it with its position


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
    try:
        value = constructor.construct_object(node, deep=True)
    except (yaml.YAMLError, ValueError, TypeError, OverflowError) as error:
        # an unknown tag (`!!python/object`), bad `!!binary`, a date like 2001-13-45
        problem = getattr(error, "problem", None) or str(error).splitlines()[0]
        raise YamlSyntaxError(f"cannot read this value: {problem}", pos) from error
    return Node("scalar", value, pos, text=str(node.value))
