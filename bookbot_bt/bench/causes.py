"""Why a trial failed: the skill that gave up (from the recording) and what the world shows."""

from __future__ import annotations

import re
from pathlib import Path

from bookbot_bt.bench.judge import Verdict


def skill_failures(path: Path) -> list[str]:
    """ "Node: reason" of every skill that failed during a recorded run, in order."""
    from bookbot_bt.record import read_recording
    from bookbot_bt.registry import load_registry

    recording = read_recording(path)
    registry = load_registry()
    skills = {
        str(node["id"]): str(node["name"])
        for node in recording.nodes
        if node.get("kind") in registry
        and not registry.skill_class(str(node["kind"])).__module__.startswith(
            "bookbot_bt.skills.builtin"
        )
    }
    feedback: dict[str, str] = {}
    out = []
    for tick in recording.ticks:
        feedback.update({str(k): str(v) for k, v in (tick.get("feedback") or {}).items()})
        for change in tick.get("changes") or ():
            node = str(change.get("id"))
            if change.get("status") == "FAILURE" and node in skills:
                out.append(f"{skills[node]}: {feedback.get(node, '')}")
    return out


def generic(reason: str) -> str:
    """A reason without its numbers, so that like failures count together."""
    text = re.sub(r"\([^)]*\)", "", reason)
    text = re.sub(r"[A-C]\d-\d-\d\d", "BOOK", text)
    text = re.sub(r"[-+]?\d+(\.\d+)?", "N", text)
    return re.sub(r"\s+", " ", text).strip()


def cause_of(failures: list[str], reason: str, verdict: Verdict, tree_success: bool) -> str:
    """A short cause: for a failure the last skill that gave up, and the world's state."""
    if tree_success:
        return f"unnoticed: {verdict.place}"
    last = failures[-1] if failures else reason
    return f"{generic(last)} [{verdict.place}]" if last else f"no reason [{verdict.place}]"
