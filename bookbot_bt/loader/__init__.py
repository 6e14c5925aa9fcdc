"""The YAML tree loader (TREES.md): find a tree, check every name and value, build it.

```python
from bookbot_bt.loader import load_tree
tree = load_tree("fetch_book", {"book": 2})     # raises TreeLoadError with every problem
tree.root                                       # the py_trees root behaviour
```
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import py_trees

from bookbot_bt.loader.build import BuiltNode, build
from bookbot_bt.loader.parse import TreeParser
from bookbot_bt.loader.problems import Problem, TreeLoadError, did_you_mean
from bookbot_bt.loader.search import available_trees, find_tree, project_trees_dir
from bookbot_bt.loader.spec import NODE_KINDS, NodeSpec, TreeFile, TreeParam
from bookbot_bt.loader.values import parse_cli_value
from bookbot_bt.loader.yamlpos import Position
from bookbot_bt.registry import Registry, closest_names, load_registry

__all__ = [
    "NODE_KINDS",
    "BuiltNode",
    "LoadedTree",
    "NodeSpec",
    "Problem",
    "TreeFile",
    "TreeLoadError",
    "TreeParam",
    "available_trees",
    "check_tree",
    "find_tree",
    "load_document",
    "load_tree",
    "parse_cli_params",
    "project_trees_dir",
    "resolve_tree",
]


@dataclass(frozen=True)
class LoadedTree:
    """A built tree: the file it came from, its root behaviour and its nodes by id."""

    file: TreeFile
    root: py_trees.behaviour.Behaviour
    nodes: tuple[BuiltNode, ...]

    @property
    def name(self) -> str:
        return self.file.name

    def skills(self) -> list[BuiltNode]:
        """The nodes that are skills (not composites or decorators)."""
        return [node for node in self.nodes if node.spec.kind not in NODE_KINDS]


def resolve_tree(name: str) -> Path:
    """The file of a tree name or path; TreeLoadError naming the closest trees if none."""
    path = find_tree(name)
    if path is None:
        known = available_trees()
        hint = did_you_mean(closest_names(name, list(known)))
        listing = ", ".join(known) or "none"
        raise TreeLoadError(
            [Problem(Position(name, 0, 0), f"no such tree{hint}; trees found: {listing}")]
        )
    return path


def check_tree(
    name: str, values: Mapping[str, Any] | None = None, *, registry: Registry | None = None
) -> TreeFile:
    """Parse and check a tree without building it; parameters may stay unbound."""
    parser = TreeParser(registry or load_registry())
    return parser.load(resolve_tree(name), dict(values or {}), allow_unbound=True)


def load_tree(
    name: str,
    values: Mapping[str, Any] | None = None,
    *,
    registry: Registry | None = None,
    allow_unbound: bool = False,
) -> LoadedTree:
    """Parse, check and build a tree (by name or path) with its parameter ``values``."""
    registry = registry or load_registry()
    parser = TreeParser(registry)
    tree_file = parser.load(resolve_tree(name), dict(values or {}), allow_unbound=allow_unbound)
    root, nodes = build(tree_file.root, registry)
    return LoadedTree(tree_file, root, tuple(nodes))


def load_document(
    document: Mapping[str, Any],
    values: Mapping[str, Any] | None = None,
    *,
    registry: Registry | None = None,
    allow_unbound: bool = False,
) -> LoadedTree:
    """Parse, check and build a tree given as a mapping (a tree file's content as data)."""
    import yaml

    name = document.get("tree") if isinstance(document, Mapping) else None
    label = f"<tree {name}>" if isinstance(name, str) else "<tree>"
    try:
        text = yaml.safe_dump(dict(document), sort_keys=False)
    except (yaml.YAMLError, TypeError, ValueError) as error:
        raise TreeLoadError(
            [Problem(Position(label, 0, 0), f"not plain YAML data: {error}")]
        ) from error
    registry = registry or load_registry()
    parser = TreeParser(registry)
    tree_file = parser.load_text(text, label, dict(values or {}), allow_unbound=allow_unbound)
    root, nodes = build(tree_file.root, registry)
    return LoadedTree(tree_file, root, tuple(nodes))


def parse_cli_params(name: str, pairs: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` strings checked against the tree's declared parameters."""
    path = resolve_tree(name)
    parser = TreeParser(load_registry())
    declared = parser.declarations(path)
    values: dict[str, Any] = {}
    problems: list[Problem] = []
    where = Position("--param", 0, 0)
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not key:
            problems.append(Problem(where, f"expected KEY=VALUE, got {pair!r}"))
            continue
        if key not in declared:
            known = ", ".join(f"{n} ({p.param.type_name})" for n, p in declared.items()) or "none"
            hint = did_you_mean(closest_names(key, list(declared)))
            problems.append(
                Problem(
                    where,
                    f"tree {path.stem} has no parameter {key!r}{hint}; its parameters: {known}",
                )
            )
            continue
        value, error = parse_cli_value(text, declared[key].param)
        if error:
            problems.append(Problem(where, f"parameter {key}: {error}"))
        values[key] = value
    if problems:
        raise TreeLoadError(problems)
    return values
