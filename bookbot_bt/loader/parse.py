"""Reading a tree file into a checked `TreeFile`, subtrees included, every problem collected."""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from bookbot_bt.loader.given import mark_call, parse_blackboard
from bookbot_bt.loader.keys import apply_subtree_remap
from bookbot_bt.loader.outcomes import outcomes
from bookbot_bt.loader.problems import Problem, TreeLoadError, did_you_mean
from bookbot_bt.loader.rules import type_errors
from bookbot_bt.loader.search import available_trees, find_tree
from bookbot_bt.loader.spec import (
    COMPOSITES,
    DECORATOR_PARAMS,
    DECORATORS,
    GUARD,
    NODE_KINDS,
    ON_HALTED,
    SUBTREE,
    NodeSpec,
    TreeFile,
    TreeParam,
    Unbound,
    readable,
)
from bookbot_bt.loader.values import check_value, parse_declarations, substitute
from bookbot_bt.loader.yamlpos import Node, Position, YamlSyntaxError, not_utf8, parse
from bookbot_bt.registry import Registry, closest_names

TOP_KEYS = ("tree", "description", "parameters", "blackboard", "root")
#: The most behaviour nodes one tree may have, its subtrees' included (docs/trees.md).
MAX_TREE_NODES = 2_000


class TreeParser:
    """Parses tree files against a skill registry, collecting problems across files."""

    def __init__(self, registry: Registry) -> None:
        self.registry = registry
        self.problems: list[Problem] = []
        self.includes: list[Path] = []
        self.node_count = 0

    def load(self, path: Path, values: Mapping[str, Any], *, allow_unbound: bool) -> TreeFile:
        """Parse ``path`` with caller ``values``; raises TreeLoadError with every problem."""
        tree = self._file(path, values, stack=(), bound_at=None, allow_unbound=allow_unbound)
        return self._checked(tree, str(path))

    def load_text(
        self, text: str, label: str, values: Mapping[str, Any], *, allow_unbound: bool
    ) -> TreeFile:
        """Parse a document that is no file (a mapping handed to `bookbot_bt.api`).

        ``label`` names it in messages; its `tree:` is its name; subtrees are looked up in
        the working directory, then where tree names are found.
        """
        tree = self._file(
            Path(label), values, stack=(), bound_at=None, allow_unbound=allow_unbound, text=text
        )
        return self._checked(tree, label)

    def _checked(self, tree: TreeFile | None, file: str) -> TreeFile:
        """The whole tree, once its type errors across nodes are counted; or TreeLoadError."""
        if tree is not None and not self.problems:
            declared = {key: entry.type_name for key, entry in tree.blackboard.items()}
            for finding in type_errors(tree.root, self.registry, declared):
                self.problems.append(Problem(finding.pos, f"{finding.message} [{finding.rule}]"))
        if self.problems or tree is None:
            raise TreeLoadError(self.problems or [Problem(Position(file, 1, 1), "empty")])
        return tree

    def declarations(self, path: Path) -> dict[str, TreeParam]:
        """Only the parameters a tree file declares; raises TreeLoadError on problems."""
        try:
            root, _ = parse(path.read_text(), str(path))
        except (OSError, UnicodeDecodeError, YamlSyntaxError):
            self.load(path, {}, allow_unbound=True)  # reports the problem properly
            raise
        declared = parse_declarations(
            root.get("parameters") if root and root.is_map else None, self.problems
        )
        if self.problems:
            raise TreeLoadError(self.problems)
        return declared

    # -- one file -------------------------------------------------------------------------
    def _file(
        self,
        path: Path,
        values: Mapping[str, Any],
        *,
        stack: tuple[Path, ...],
        bound_at: Position | None,
        allow_unbound: bool,
        text: str | None = None,
    ) -> TreeFile | None:
        file = str(path)
        text_given = text is not None
        if text is None:
            try:
                text = path.read_text()
            except OSError as error:
                self.problems.append(
                    Problem(Position(file, 1, 1), f"cannot read: {error.strerror}")
                )
                return None
            except UnicodeDecodeError as error:
                self.problems.append(Problem(Position(file, 1, 1), not_utf8(error)))
                return None
        try:
            root, duplicates = parse(text, file)
        except YamlSyntaxError as error:
            self.problems.append(Problem(error.pos, error.message))
            return None
        self.problems.extend(Problem(pos, message) for pos, message in duplicates)
        start = Position(file, 1, 1)
        if root is None or not root.is_map:
            self.problems.append(
                Problem(
                    root.pos if root else start, "a tree file is a mapping with `tree` and `root`"
                )
            )
            return None
        self._unknown_keys("", "top-level key", root, TOP_KEYS)
        name_node = root.get("tree")
        stem = path.stem
        if text_given and name_node is not None and isinstance(name_node.value, str):
            stem = name_node.value  # a document that is no file is named by its `tree:`
        if name_node is None:
            self.problems.append(Problem(start, f"missing `tree: {stem}`"))
        elif name_node.text != stem:
            self.problems.append(
                Problem(
                    name_node.pos,
                    f"`tree: {name_node.text}` must equal the file's stem {path.stem!r}",
                )
            )
        description_node = root.get("description")
        description = str(description_node.value) if description_node is not None else ""
        declared = parse_declarations(root.get("parameters"), self.problems)
        given = parse_blackboard(root.get("blackboard"), self.problems)
        scope = self._bind(declared, values, file, bound_at, allow_unbound)
        root_node = root.get("root")
        if root_node is None:
            self.problems.append(Problem(start, "missing `root`: the tree's top node"))
            return None
        spec = self._node(root_node, scope, (*stack, path))
        if spec is None:
            return None
        return TreeFile(
            name=stem,
            path=path,
            description=description,
            params=declared,
            values={k: v for k, v in scope.items() if not isinstance(v, Unbound)},
            root=spec,
            sha256=hashlib.sha256(text.encode()).hexdigest(),
            includes=tuple(self.includes),
            blackboard=given,
        )

    def _bind(
        self,
        declared: Mapping[str, TreeParam],
        values: Mapping[str, Any],
        file: str,
        bound_at: Position | None,
        allow_unbound: bool,
    ) -> dict[str, Any]:
        where = bound_at or Position(file, 1, 1)
        scope: dict[str, Any] = {}
        for name, value in values.items():
            if name not in declared:
                known = ", ".join(declared) or "none"
                hint = did_you_mean(closest_names(name, list(declared)))
                self.problems.append(
                    Problem(
                        where,
                        f"tree {Path(file).stem} has no parameter {name!r}{hint}"
                        f" (its parameters: {known})",
                    )
                )
                continue
            checked, error = check_value(value, declared[name].param)
            if error:
                self.problems.append(Problem(where, f"parameter {name}: {error}"))
            scope[name] = checked
        for name, tree_param in declared.items():
            if name in scope:
                continue
            if not tree_param.param.required:
                scope[name] = tree_param.param.default
            elif allow_unbound:
                scope[name] = Unbound(name, tree_param.param)
            else:
                self.problems.append(
                    Problem(where, f"tree {Path(file).stem}: parameter {name!r} needs a value")
                )
                scope[name] = Unbound(name, tree_param.param)
        return scope

    # -- nodes ----------------------------------------------------------------------------
    def _node(
        self, node: Node, scope: Mapping[str, Any], stack: tuple[Path, ...]
    ) -> NodeSpec | None:
        self.node_count += 1
        if self.node_count > MAX_TREE_NODES:
            if self.node_count == MAX_TREE_NODES + 1:  # said once, where it happened
                message = f"more than {MAX_TREE_NODES} nodes (subtrees included), over the limit"
                self.problems.append(Problem(node.pos, message))
            return None
        if not node.is_map or len(node.items) != 1:
            if node.is_map and len(node.items) > 1:
                kinds = ", ".join(node.key_names())
                message = f"a node has exactly one kind, this one has {len(node.items)}: {kinds}"
            else:
                message = "a node is a mapping with one key, its kind (e.g. `success: {}`)"
            self.problems.append(Problem(node.pos, message))
            return None
        key_node, body = node.items[0]
        kind = str(key_node.value)
        hook_node = body.get(ON_HALTED) if body.is_map else None
        # A skill's `remap` moves its declared keys; on any other node it moves the keys of
        # every node beneath (`bookbot_bt.loader.keys`).
        remap_node = body.get("remap") if body.is_map and kind not in self.registry else None
        if hook_node is not None or remap_node is not None:
            kept = tuple(i for i in body.items if i[1] is not hook_node and i[1] is not remap_node)
            body = Node("map", None, body.pos, kept)
        spec = self._kind(kind, key_node.pos, body, scope, stack)
        if spec is not None and hook_node is not None:
            hook = self._node(hook_node, scope, stack)
            if hook is not None:
                spec = NodeSpec(
                    kind=ON_HALTED,
                    name=f"On halted: {hook.name}",
                    pos=hook_node.pos,
                    children=[spec],
                    origin=hook_node.pos.file,
                    hook=hook,
                )
        if spec is not None and remap_node is not None:
            tree = body.get("tree") if kind == SUBTREE else None
            label = f"subtree {tree.value}" if tree is not None else kind
            self.problems.extend(
                Problem(where, f"{label}: {message}")
                for where, message in apply_subtree_remap(spec, remap_node, self.registry)
            )
        return spec

    def _kind(
        self,
        kind: str,
        pos: Position,
        body: Node,
        scope: Mapping[str, Any],
        stack: tuple[Path, ...],
    ) -> NodeSpec | None:
        if kind in COMPOSITES:
            return self._composite(kind, pos, body, scope, stack)
        if kind in DECORATORS:
            return self._decorator(kind, pos, body, scope, stack)
        if kind == GUARD:
            return self._guard(pos, body, scope, stack)
        if kind == SUBTREE:
            return self._subtree(pos, body, scope, stack)
        if kind in self.registry:
            return self._skill(kind, pos, body, scope)
        hint = closest_names(kind, [*NODE_KINDS, *self.registry])
        self.problems.append(
            Problem(pos, f"unknown node kind or skill {kind!r}{did_you_mean(hint)}")
        )
        return None

    def _body(self, kind: str, pos: Position, body: Node, allowed: tuple[str, ...]) -> bool:
        if body.kind == "scalar" and body.value is None:
            return True
        if not body.is_map:
            self.problems.append(Problem(body.pos, f"{kind}: expected a mapping"))
            return False
        self._unknown_keys(f"{kind}: ", "key", body, allowed)
        return True

    def _unknown_keys(
        self, prefix: str, label: str, mapping: Node, allowed: tuple[str, ...]
    ) -> None:
        """One problem per key of ``mapping`` not in ``allowed``, at the key."""
        for key in mapping.key_names():
            if key not in allowed:
                where = mapping.key_node(key)
                hint = did_you_mean(closest_names(key, allowed))
                self.problems.append(
                    Problem(
                        where.pos if where else mapping.pos,
                        f"{prefix}unknown {label} {key!r}{hint} (expected {', '.join(allowed)})",
                    )
                )

    def _label(self, kind: str, body: Node, scope: Mapping[str, Any]) -> str:
        name_node = body.get("name") if body.is_map else None
        if name_node is None:
            return readable(kind)
        value = substitute(name_node, scope, self.problems)
        if not isinstance(value, str) or not value:
            self.problems.append(Problem(name_node.pos, "`name` must be a non-empty string"))
            return readable(kind)
        return value

    def _setting(
        self, kind: str, body: Node, key: str, scope: Mapping[str, Any], default: Any = None
    ) -> Any:
        value_node = body.get(key) if body.is_map else None
        if value_node is None:
            if default is None:
                self.problems.append(Problem(body.pos, f"{kind}: missing `{key}`"))
            return default
        value = substitute(value_node, scope, self.problems)
        if key in DECORATOR_PARAMS:
            value, error = check_value(value, DECORATOR_PARAMS[key])
            if error:
                self.problems.append(Problem(value_node.pos, f"{kind}: `{key}` {error}"))
            elif DECORATOR_PARAMS[key].type is int and isinstance(value, int) and value == 0:
                self.problems.append(
                    Problem(value_node.pos, f"{kind}: `{key}` must be at least 1, or -1 for ever")
                )
        return value

    def _composite(
        self,
        kind: str,
        pos: Position,
        body: Node,
        scope: Mapping[str, Any],
        stack: tuple[Path, ...],
    ) -> NodeSpec | None:
        spec = NodeSpec(kind=kind, name=readable(kind), pos=pos, origin=pos.file)
        if kind == "parallel":
            spec.settings["policy"] = "all"
        else:
            spec.settings["memory"] = kind == "sequence"
        if body.is_seq:
            children_node: Node | None = body
        else:
            allowed = (
                ("name", "children", "policy")
                if kind == "parallel"
                else ("name", "memory", "children")
            )
            if not self._body(kind, pos, body, allowed):
                return None
            spec.name = self._label(kind, body, scope)
            children_node = body.get("children") if body.is_map else None
            if kind == "parallel":
                policy = self._setting(kind, body, "policy", scope, default="all")
                if policy not in ("all", "one"):
                    self.problems.append(
                        Problem(pos, f"parallel: policy must be all or one, got {policy!r}")
                    )
                spec.settings["policy"] = policy
            else:
                memory = self._setting(kind, body, "memory", scope, default=kind == "sequence")
                if not isinstance(memory, bool):
                    self.problems.append(Problem(pos, f"{kind}: memory must be true or false"))
                spec.settings["memory"] = memory
        if children_node is None or not children_node.is_seq or not children_node.items:
            where = children_node.pos if children_node is not None else pos
            self.problems.append(Problem(where, f"{kind}: `children` must be a non-empty list"))
            return spec
        for child in children_node.items:
            child_spec = self._node(child, scope, stack)
            if child_spec is not None:
                spec.children.append(child_spec)
        return spec

    def _decorator(
        self,
        kind: str,
        pos: Position,
        body: Node,
        scope: Mapping[str, Any],
        stack: tuple[Path, ...],
    ) -> NodeSpec | None:
        setting = DECORATORS[kind]
        allowed = ("name", "child") if setting is None else ("name", setting, "child")
        if not self._body(kind, pos, body, allowed) or not body.is_map:
            if body.kind == "scalar":
                self.problems.append(Problem(body.pos, f"{kind}: missing `child`"))
            return None
        spec = NodeSpec(kind=kind, name=self._label(kind, body, scope), pos=pos, origin=pos.file)
        if setting is not None:
            spec.settings[setting] = self._setting(kind, body, setting, scope)
        child_node = body.get("child")
        if child_node is None:
            self.problems.append(Problem(body.pos, f"{kind}: missing `child`"))
            return spec
        child = self._node(child_node, scope, stack)
        if child is not None:
            spec.children.append(child)
        return spec

    def _guard(
        self, pos: Position, body: Node, scope: Mapping[str, Any], stack: tuple[Path, ...]
    ) -> NodeSpec | None:
        if not self._body(GUARD, pos, body, ("name", "while", "child")) or not body.is_map:
            self.problems.append(
                Problem(pos, "guard: expected {while: {check: {...}}, child: ...}")
            )
            return None
        spec = NodeSpec(kind=GUARD, name=self._label(GUARD, body, scope), pos=pos, origin=pos.file)
        condition_node, child_node = body.get("while"), body.get("child")
        for key, value in (("while", condition_node), ("child", child_node)):
            if value is None:
                self.problems.append(Problem(body.pos, f"guard: missing `{key}`"))
        if condition_node is None or child_node is None:
            return spec
        if condition_node.is_map and condition_node.get("key") is not None:
            check = Node("scalar", "check", condition_node.pos, text="check")
            condition_node = Node("map", None, condition_node.pos, ((check, condition_node),))
        condition = self._node(condition_node, scope, stack)
        child = self._node(child_node, scope, stack)
        if condition is not None:
            if outcomes(condition, self.registry).running:
                self.problems.append(
                    Problem(
                        condition_node.pos,
                        "guard: the `while` condition must finish in the tick it starts "
                        "(checks, success, failure, set, log and composites of them)",
                    )
                )
            spec.children.append(condition)
        if child is not None:
            spec.children.append(child)
        return spec

    def _subtree(
        self, pos: Position, body: Node, scope: Mapping[str, Any], stack: tuple[Path, ...]
    ) -> NodeSpec | None:
        if not self._body(SUBTREE, pos, body, ("tree", "name", "with")) or not body.is_map:
            self.problems.append(Problem(pos, "subtree: expected {tree: NAME, with: {...}}"))
            return None
        name_node = body.get("tree")
        if name_node is None or not isinstance(name_node.value, str):
            self.problems.append(Problem(pos, "subtree: missing `tree: NAME`"))
            return None
        here = Path(pos.file).parent
        path = find_tree(name_node.value, near=here)
        if path is None:
            hint = closest_names(name_node.value, list(available_trees(here)))
            self.problems.append(
                Problem(name_node.pos, f"subtree: no tree {name_node.value!r}{did_you_mean(hint)}")
            )
            return None
        if path in stack:
            cycle = " -> ".join(p.stem for p in (*stack[stack.index(path) :], path))
            self.problems.append(Problem(name_node.pos, f"subtree cycle: {cycle}"))
            return None
        with_node = body.get("with")
        bound: dict[str, Any] = {}
        if with_node is not None:
            if not with_node.is_map:
                self.problems.append(Problem(with_node.pos, "subtree: `with` must be a mapping"))
            else:
                bound = {
                    key.value: substitute(value, scope, self.problems)
                    for key, value in with_node.items
                }
        self.includes.append(path)
        tree = self._file(
            path,
            bound,
            stack=stack,
            bound_at=with_node.pos if with_node else pos,
            allow_unbound=True,
        )
        if tree is None:
            return None
        mark_call(tree.root, tree.name, pos, dict(tree.blackboard))
        if body.get("name") is not None:
            tree.root.name = self._label(SUBTREE, body, scope)
        return tree.root

    def _skill(
        self, kind: str, pos: Position, body: Node, scope: Mapping[str, Any]
    ) -> NodeSpec | None:
        skill_spec = self.registry.spec(kind)
        allowed = ("name", "remap", *skill_spec.params)
        if not self._body(kind, pos, body, allowed):
            return None
        spec = NodeSpec(kind=kind, name=self._label(kind, body, scope), pos=pos, origin=pos.file)
        given = {key.value: (key, value) for key, value in body.items} if body.is_map else {}
        for pname, param in skill_spec.params.items():
            if pname not in given:
                if param.required:
                    self.problems.append(
                        Problem(pos, f"{kind}: missing required parameter `{pname}`")
                    )
                continue
            _, value_node = given[pname]
            value, error = check_value(substitute(value_node, scope, self.problems), param)
            if error:
                self.problems.append(Problem(value_node.pos, f"{kind}: `{pname}` {error}"))
            spec.settings[pname] = value
        if not any(isinstance(value, Unbound) for value in spec.settings.values()):
            for message in self.registry.skill_class(kind).check_params(spec.settings):
                self.problems.append(Problem(pos, f"{kind}: {message}"))
        remap_entry = given.get("remap")
        if remap_entry is not None:
            dynamic = [spec.settings.get(name) for name in skill_spec.key_params]
            keys = (*skill_spec.keys, *(k for k in dynamic if isinstance(k, str)))
            self._remap(kind, remap_entry[1], keys, spec)
        return spec

    def _remap(self, kind: str, node: Node, keys: tuple[str, ...], spec: NodeSpec) -> None:
        if not node.is_map:
            self.problems.append(Problem(node.pos, f"{kind}: `remap` maps declared keys to keys"))
            return
        for key_node, target in node.items:
            key = str(key_node.value)
            if key not in keys:
                known = ", ".join(keys) or "none"
                self.problems.append(
                    Problem(
                        key_node.pos,
                        f"{kind}: remap of undeclared key {key!r}"
                        f"{did_you_mean(closest_names(key, list(keys)))} (declared: {known})",
                    )
                )
            elif not isinstance(target.value, str) or not target.value.startswith("/"):
                self.problems.append(
                    Problem(target.pos, f"{kind}: remap target must be an absolute key")
                )
            else:
                spec.remap[key] = target.value
