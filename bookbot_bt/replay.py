"""Reading a recording back: its timeline, and the tree as it stood at a tick."""

from __future__ import annotations

from typing import Any

import py_trees

from bookbot_bt.display import dot_graph
from bookbot_bt.loader.spec import DECORATORS
from bookbot_bt.record import Recording

_SYMBOLS = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}


def timeline(recording: Recording) -> str:
    """One line per status change, with the header first and the result last."""
    header = recording.header
    names = {node["id"]: node["name"] for node in recording.nodes}
    lines = [
        f"{header['tree']} ({header.get('file', '?')}, sha256 {str(header.get('sha256'))[:12]})",
        f"parameters {header.get('parameters', {})}, seed {header.get('seed')}",
    ]
    feedback: dict[str, str] = {}
    for record in recording.ticks:
        feedback.update(record.get("feedback", {}))
        for change in record.get("changes", []):
            note = feedback.get(change["id"], "")
            lines.append(
                f"[{record['clock_s']:8.2f} s tick {record['tick']:5d}] "
                f"{names.get(change['id'], change['id'])}: {change['status']}"
                + (f"  ({note})" if note else "")
            )
        for key, value in record.get("writes", {}).items():
            lines.append(
                f"[{record['clock_s']:8.2f} s tick {record['tick']:5d}]   {key} = {_short(value)}"
            )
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


def tree_at_text(recording: Recording, tick: int) -> str:
    """The tree's nodes with statuses and feedback after ``tick``, as indented text."""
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


def ghost_tree(recording: Recording, tick: int) -> Any:
    """A pydot graph of the recorded tree, coloured by the statuses at ``tick``."""
    behaviours: dict[str, py_trees.behaviour.Behaviour] = {}
    for node in recording.nodes:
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
        elif kind in DECORATORS:
            behaviour = _GhostDecorator(node["name"])
        else:
            behaviour = py_trees.behaviours.Dummy(node["name"])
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
    root = behaviours[recording.nodes[0]["id"]]
    statuses = recording.statuses_at(tick)
    return dot_graph(root, statuses={str(behaviours[i].id): s for i, s in statuses.items()})


class _GhostDecorator(py_trees.decorators.Decorator):
    """A decorator that stands in for a recorded one (its child is attached later)."""

    def __init__(self, name: str) -> None:
        super().__init__(name=name, child=py_trees.behaviours.Dummy("placeholder"))

    def adopt(self, child: py_trees.behaviour.Behaviour) -> None:
        self.children = [child]
        self.decorated = child
        child.parent = self

    def update(self) -> py_trees.common.Status:
        return self.decorated.status
