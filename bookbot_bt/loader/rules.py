"""The linter's rules (`bookbot_bt.loader.lint`), each a function over the checked tree."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Mapping

from bookbot_bt.loader.keys import node_keys
from bookbot_bt.loader.lint import Finding
from bookbot_bt.loader.outcomes import outcomes
from bookbot_bt.loader.spec import FOREVER, GUARD, ON_HALTED, NodeSpec, SubtreeCall
from bookbot_bt.registry import Registry
from bookbot_bt.skills.builtin.check import ORDERS, kind_of

REACTIVE = ("sequence", "selector", "fallback")
MEMORY_NAMES = {"sequence": "Sequence", "selector": "Fallback", "fallback": "Fallback"}
TYPE_KINDS = {bool: "bool", int: "number", float: "number", str: "str", list: "list"}
#: A declared type name (`parameters:`, `blackboard:`) -> the kind checks compare.
TYPE_KINDS_BY_NAME = {
    "bool": "bool",
    "int": "number",
    "float": "number",
    "str": "str",
    "list": "list",
}


def run_rules(root: NodeSpec, registry: Registry, given: frozenset[str]) -> list[Finding]:
    findings: list[Finding] = []
    findings.extend(_reactive_running(root, registry))
    findings.extend(_unreachable(root, registry))
    findings.extend(_timeouts(root, registry, inside_timeout=False))
    findings.extend(_keys(root, registry, given))
    findings.extend(type_errors(root, registry))
    return findings


def _label(spec: NodeSpec) -> str:
    return (
        f"{spec.kind} {spec.name!r}"
        if spec.name.lower() != spec.kind.replace("_", " ")
        else spec.kind
    )


def _reactive_running(root: NodeSpec, registry: Registry) -> Iterator[Finding]:
    for spec in root.walk():
        if spec.kind not in REACTIVE or spec.settings.get("memory") is not False:
            continue
        for child in spec.children[:-1]:
            if outcomes(child, registry).running:
                later = len(spec.children) - spec.children.index(child) - 1
                yield Finding(
                    child.pos,
                    "reactive-running",
                    f"{_label(child)} can stay RUNNING across ticks ahead of {later} more "
                    f"child{'ren' if later > 1 else ''} of a {spec.kind} without memory "
                    f"(at {spec.pos.line}:{spec.pos.column}), which restarts it on every tick "
                    "and so preempts what comes after it",
                    f"give that {spec.kind} `memory: true` (BT.CPP's {MEMORY_NAMES[spec.kind]}),"
                    " or put only conditions (check) ahead of the last child",
                )
                break


def _unreachable(root: NodeSpec, registry: Registry) -> Iterator[Finding]:
    for spec in root.walk():
        if spec.kind in ("sequence", GUARD):
            blocked, why = (lambda o: not o.success), "never succeeds"
        elif spec.kind in ("selector", "fallback"):
            blocked, why = (lambda o: not o.failure), "never fails"
        else:
            continue
        for before, after in zip(spec.children, spec.children[1:], strict=False):
            if blocked(outcomes(before, registry)):
                yield Finding(
                    after.pos,
                    "unreachable",
                    f"{_label(after)} can never run: {_label(before)} before it in the "
                    f"{spec.kind} {why}",
                    f"remove it, or change {_label(before)} "
                    f"({before.pos.line}:{before.pos.column}) so that it can "
                    f"{'succeed' if why == 'never succeeds' else 'fail'}",
                )
                break


def _timeouts(spec: NodeSpec, registry: Registry, *, inside_timeout: bool) -> Iterator[Finding]:
    if spec.kind == "timeout":
        seconds = spec.settings.get("seconds")
        least = outcomes(spec.children[0], registry).min_s if spec.children else 0.0
        if isinstance(seconds, (int, float)) and least > seconds:
            yield Finding(
                spec.pos,
                "timeout-too-short",
                f"timeout of {seconds:g} s is shorter than its child's own minimum of "
                f"{least:g} s: it always times out",
                f"raise `seconds` to more than {least:g}, or shorten the child",
            )
    forever = spec.kind == "until_success" or (
        spec.kind == "retry" and spec.settings.get("attempts") == FOREVER
    )
    if forever and not inside_timeout:
        yield Finding(
            spec.pos,
            "retry-forever",
            f"{_label(spec)} retries for ever: with no `timeout` around it, a child that "
            "keeps failing keeps the tree running for ever",
            "wrap it in `timeout: {seconds: S, child: ...}`, or give `attempts` a number",
        )
    inner = inside_timeout or spec.kind == "timeout"
    for child in spec.children:
        yield from _timeouts(child, registry, inside_timeout=inner)
    if spec.kind == ON_HALTED and spec.hook is not None:
        yield from _timeouts(spec.hook, registry, inside_timeout=False)


def _keys(root: NodeSpec, registry: Registry, given: frozenset[str]) -> Iterator[Finding]:
    nodes = [(spec, node_keys(spec, registry)) for spec in root.walk()]
    writers: Counter[str] = Counter()
    for _, keys in nodes:
        if keys is not None:
            writers.update(set(keys.writes.values()))
    written = set(given) | set(writers)
    # a key a subtree declares its caller writes is told of once, at the call (below)
    provided = _provided(root)
    for spec, keys in nodes:
        if spec.kind == "check" and spec.settings.get("exists") is False:
            continue  # a check that a key is not set needs no writer
        for used in keys.reads.values() if keys is not None else ():
            if used not in written and used not in provided.get(id(spec), ()):
                yield Finding(
                    spec.pos,
                    "unwritten-key",
                    f"{_label(spec)} reads {used}, which no node of the tree writes and no "
                    "caller gives",
                    f"write {used} before (e.g. `set: {{key: {used}, value: ...}}`), remap the "
                    "read to a key that is written, declare it in the tree's `blackboard:`, "
                    "or give it (`validate --key`)",
                )
    yield from _calls(root, registry, writers, given)


def _provided(root: NodeSpec) -> dict[int, frozenset[str]]:
    """Each node (by id) -> the keys the subtree calls around it declare as given."""
    found: dict[int, frozenset[str]] = {}

    def visit(spec: NodeSpec, outer: frozenset[str]) -> None:
        inner = outer | {key for call in spec.calls for key in call.inputs.values()}
        found[id(spec)] = inner
        for child in spec.children:
            visit(child, inner)
        if spec.hook is not None:
            visit(spec.hook, inner)

    visit(root, frozenset())
    return found


def _calls(
    root: NodeSpec, registry: Registry, writers: Counter[str], given: frozenset[str]
) -> Iterator[Finding]:
    """Each subtree call whose `blackboard:` keys nothing outside the subtree writes."""
    types = _written_types(root, registry)

    def visit(spec: NodeSpec, outer: frozenset[str]) -> Iterator[Finding]:
        outside = _written_outside(spec, registry, writers) if spec.calls else set()
        for index, call in enumerate(spec.calls):
            # a key an enclosing call declares too is told of at that call
            around = outer | {
                key for later in spec.calls[index + 1 :] for key in later.inputs.values()
            }
            for declared, used in call.inputs.items():
                if used in outside or used in given or used in around:
                    yield from _key_type(call, declared, used, types.get(used, set()))
                    continue
                yield Finding(
                    call.pos,
                    "unwritten-key",
                    f"subtree {call.tree} reads {_as(declared, used)} (its `blackboard:`), which "
                    "no node of the caller writes and no caller gives",
                    f"write {used} before the call, remap the subtree's {declared} to a key the "
                    f"caller writes (`remap: {{{declared}: /...}}`), or give it "
                    "(`blackboard:` of this tree, `validate --key`)",
                )
        inner = outer | {key for call in spec.calls for key in call.inputs.values()}
        for child in spec.children:
            yield from visit(child, inner)
        if spec.hook is not None:
            yield from visit(spec.hook, inner)

    yield from visit(root, frozenset())


def _written_outside(spec: NodeSpec, registry: Registry, writers: Counter[str]) -> set[str]:
    """The keys some node of the whole tree writes that is not beneath ``spec``."""
    inside: Counter[str] = Counter()
    for node in spec.walk():
        keys = node_keys(node, registry)
        if keys is not None:
            inside.update(set(keys.writes.values()))
    return {key for key, count in writers.items() if count > inside[key]}


def _key_type(call: SubtreeCall, declared: str, used: str, written: set[str]) -> Iterator[Finding]:
    """A finding when the caller writes a declared key with another type than declared."""
    wanted = TYPE_KINDS_BY_NAME.get(call.types.get(declared, "any"))
    if not wanted or len(written) != 1 or written & {wanted, "unknown", "null"}:
        return
    yield Finding(
        call.pos,
        "key-type",
        f"subtree {call.tree} declares {_as(declared, used)} as a {wanted}, but the caller "
        f"writes it as a {next(iter(written))}",
        f"write {used} as a {wanted}, or remap the subtree's {declared} to a key that is",
    )


def _as(declared: str, used: str) -> str:
    return used if used == declared else f"{declared} (remapped to {used})"


def type_errors(
    root: NodeSpec, registry: Registry, declared: Mapping[str, str] | None = None
) -> list[Finding]:
    """`check` nodes comparing with a value of another type than their key's writers'.

    ``declared``: the tree's own `blackboard:` keys -> their type names; the keys subtrees
    beneath declare count with their declared types too.
    """
    types = _written_types(root, registry)
    given = dict(declared or {})
    for spec in root.walk():
        for call in spec.calls:
            given.update({call.inputs[key]: name for key, name in call.types.items()})
    for key, name in given.items():
        types.setdefault(key, set()).add(TYPE_KINDS_BY_NAME.get(name, "unknown"))
    return [
        finding
        for spec in root.walk()
        if spec.kind == "check"
        for finding in _check_type(spec, types)
    ]


def _written_types(root: NodeSpec, registry: Registry) -> dict[str, set[str]]:
    """Each key -> the kinds of value its writers write ("unknown" when not declared)."""
    types: dict[str, set[str]] = {}
    for spec in root.walk():
        keys = node_keys(spec, registry)
        if keys is None:
            continue
        skill = registry.spec(spec.kind)
        for declared, used in keys.writes.items():
            if spec.kind == "set":
                kind = kind_of(spec.settings.get("value"))
            elif declared in skill.types:
                kind = TYPE_KINDS[skill.types[declared]]
            else:
                kind = "unknown"
            types.setdefault(used, set()).add(kind)
    return types


def _check_type(spec: NodeSpec, types: dict[str, set[str]]) -> Iterator[Finding]:
    key = str(spec.settings.get("key", ""))
    key = spec.remap.get(key if key.startswith("/") else f"/{key}", key)
    written = types.get(key, set())
    if not written or "unknown" in written or "null" in written or len(written) != 1:
        return
    (wanted,) = written
    for op, value in spec.settings.items():
        if op in ("key", "exists") or value is None:
            continue
        values = value if op == "in" and isinstance(value, list) else [value]
        for item in values:
            kind = kind_of(item)
            if kind == wanted or kind == "other" or (op in ORDERS and wanted == kind == "str"):
                continue
            yield Finding(
                spec.pos,
                "check-type",
                f"check `{op}: {item!r}` compares a {kind} with {key}, which is written as a "
                f"{wanted}: it can never hold",
                f"compare with a {wanted}",
                severity="error",
            )
            return
