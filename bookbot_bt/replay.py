"""Reading a recording back: its timeline, and the tree as it stood at a tick.

The tree is rebuilt from the header (each node's kind and settings) by the loader's own
`build`, with every skill replaced by a stand-in of the same name, so that it draws as the
live tree drew: the same composites with the same memory and policy, the same decorators.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import py_trees

from bookbot_bt.display import dot_graph
from bookbot_bt.loader.build import build
from bookbot_bt.loader.spec import NODE_KINDS, NodeSpec
from bookbot_bt.loader.yamlpos import Position
from bookbot_bt.recording import Recording, RecordingError

_SYMBOLS = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}


def timeline(recording: Recording) -> str:
    """One line per status change, with the header first and the result last."""
    header = recording.header
    names = {node["id"]: node["name"] for node in recording.nodes}
    lines = [
        f"{header['tree']} ({header.get('file', '?')}, sha256 {str(header.get('sha256'))[:12]})",
        f"parameters {_short(header.get('parameters', {}))}, seed {header.get('seed')}",
    ]
    feedback: dict[str, str] = {}
    for record in recording.ticks:
        feedback.update(record.get("feedback", {}))
        stamp = f"[{float(record['clock_s']):8.2f} s tick {record['tick']:5d}]"
        for change in record.get("changes", []):
            note = feedback.get(change["id"], "")
            lines.append(
                f"{stamp} {names.get(change['id'], change['id'])}: {change['status']}"
                + (f"  ({note})" if note else "")
            )
        for key, value in record.get("writes", {}).items():
            lines.append(f"{stamp}   {key} = {_short(value)}")
    if recording.halt is not None:
        lines.append(
            f"halted: {recording.halt.get('reason')}; terminated {recording.halt.get('running')}"
        )
    if recording.end is not None:
        end = recording.end
        lines.append(
            f"{end.get('result')} after {end.get('ticks')} ticks, clock {end.get('clock_s')} s, "
            f"wall {end.get('wall_s')} s"
        )
    else:
        lines.append("(the recording has no end: the run did not finish)")
    return "\n".join(lines)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 100 else text[:97] + "..."


def check_tick(recording: Recording, tick: int) -> None:
    """RecordingError unless 0 <= ``tick`` <= the last tick of the recording."""
    last = recording.last_tick
    if not 0 <= tick <= last:
        raise RecordingError(f"--at {tick}: the recording has ticks 0 to {last}")


@dataclass(frozen=True)
class GhostTree:
    """The recorded tree as it stood after a tick: statuses and feedback set, visits known."""

    root: py_trees.behaviour.Behaviour
    behaviours: dict[str, py_trees.behaviour.Behaviour]
    visited: dict[Any, py_trees.common.Status] | None
    previously_visited: dict[Any, py_trees.common.Status] | None

    def text(self) -> str:
        """py_trees' unicode drawing with statuses (what the live view drew)."""
        return str(
            py_trees.display.unicode_tree(
                self.root,
                show_status=True,
                visited=self.visited,
                previously_visited=self.previously_visited,
            )
        )

    def dot(self) -> Any:
        """A pydot graph coloured by status (as `bookbot show` draws the live tree)."""
        statuses = {str(b.id): b.status.name for b in self.behaviours.values()}
        return dot_graph(self.root, statuses=statuses)


def ghost_tree(recording: Recording, tick: int) -> GhostTree:
    """The tree of ``recording`` with each node's status and feedback after ``tick``."""
    check_tick(recording, tick)
    behaviours = _rebuild(recording)
    statuses = recording.statuses_at(tick)
    feedback = recording.feedback_at(tick)
    for node_id, behaviour in behaviours.items():
        behaviour.status = py_trees.common.Status[statuses.get(node_id, "INVALID")]
        behaviour.feedback_message = feedback.get(node_id, "")
    visits = recording.visited_at(tick)
    visited = previously = None
    if visits is not None:
        visited = {behaviours[i].id: behaviours[i].status for i in visits[0]}
        previously = {behaviours[i].id: behaviours[i].status for i in visits[1]}
    root = behaviours[recording.nodes[0]["id"]]
    return GhostTree(root, behaviours, visited, previously)


def tree_at_text(recording: Recording, tick: int) -> str:
    """The tree's nodes with statuses and feedback after ``tick``, as indented text."""
    check_tick(recording, tick)
    statuses = recording.statuses_at(tick)
    feedback = recording.feedback_at(tick)
    depth = {node["id"]: node["id"].count(".") for node in recording.nodes}
    lines = [f"{recording.header['tree']} at tick {tick}"]
    for node in recording.nodes:
        status = statuses.get(node["id"], "INVALID")
        note = feedback.get(node["id"], "")
        lines.append(
            "    " * depth[node["id"]]
            + f"[{_SYMBOLS.get(status, '?')}] {node['name']} ({node['kind']})"
            + (f" -- {note}" if note else "")
        )
    return "\n".join(lines)


class _StandIn(py_trees.behaviour.Behaviour):
    """A recorded skill: its name, nothing else (it is never ticked)."""

    def __init__(self, name: str, params: Any = None, remap: Any = None) -> None:
        super().__init__(name)

    def update(self) -> py_trees.common.Status:
        return self.status


class _StandInRegistry:
    """What `build` asks of a registry: a class for each skill kind."""

    def skill_class(self, kind: str) -> type[_StandIn]:
        return _StandIn


def _rebuild(recording: Recording) -> dict[str, py_trees.behaviour.Behaviour]:
    """Behaviours by node id, built from the header; a guessing fallback for old headers."""
    if not all(isinstance(node.get("settings"), dict) for node in recording.nodes):
        return _guess(recording)  # a version 1 header: no settings
    specs: dict[str, NodeSpec] = {}
    root: NodeSpec | None = None
    for node in recording.nodes:
        spec = NodeSpec(
            kind=node["kind"],
            name=node["name"],
            pos=Position(str(node.get("file", "")), int(node.get("line", 0)), 0),
            settings=dict(node["settings"]),
        )
        specs[node["id"]] = spec
        parent = node.get("parent")
        if parent is None:
            root = spec
        else:
            specs[parent].children.append(spec)
    assert root is not None
    try:
        _, built = build(root, _StandInRegistry())  # type: ignore[arg-type]
    except Exception:  # settings this version cannot build (or none): draw what is known
        return _guess(recording)
    behaviours = {str(node.id): node.behaviour for node in built}
    if set(behaviours) != set(specs):  # a header whose parents do not give its own ids
        return _guess(recording)  # (a leaf under a leaf, say): keep every listed node
    return behaviours


def _guess(recording: Recording) -> dict[str, py_trees.behaviour.Behaviour]:
    behaviours: dict[str, py_trees.behaviour.Behaviour] = {}
    for node in recording.nodes:
        category = node.get("category")
        kind = node["kind"]
        behaviour: py_trees.behaviour.Behaviour
        if kind == "sequence":
            behaviour = py_trees.composites.Sequence(node["name"], memory=True)
        elif kind in ("selector", "fallback"):
            behaviour = py_trees.composites.Selector(node["name"], memory=False)
        elif kind == "parallel":
            behaviour = py_trees.composites.Parallel(
                node["name"], policy=py_trees.common.ParallelPolicy.SuccessOnAll()
            )
        elif category == "composite":
            behaviour = py_trees.composites.Sequence(node["name"], memory=False)
        elif category == "decorator" or kind in NODE_KINDS:
            behaviour = _GhostDecorator(node["name"])
        else:
            behaviour = _StandIn(node["name"])
        behaviours[node["id"]] = behaviour
    for node in recording.nodes:
        parent = node.get("parent")
        if parent is None:
            continue
        owner = behaviours[parent]
        if isinstance(owner, _GhostDecorator):
            owner.adopt(behaviours[node["id"]])
        elif isinstance(owner, py_trees.composites.Composite):
            owner.add_child(behaviours[node["id"]])
    return behaviours


class _GhostDecorator(py_trees.decorators.Decorator):
    """A decorator that stands in for a recorded one (its child is attached later)."""

    def __init__(self, name: str) -> None:
        super().__init__(name=name, child=_StandIn("placeholder"))

    def adopt(self, child: py_trees.behaviour.Behaviour) -> None:
        self.children = [child]
        self.decorated = child
        child.parent = self

    def update(self) -> py_trees.common.Status:
        return self.decorated.status
