"""A recording read back (from either format): header, ticks, halt and end records."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Recording:
    """A checked recording: every field the replay reads has its documented type.

    ``warnings`` says what the reader forgave (a partial last line of a run that died).
    """

    header: Mapping[str, Any]
    ticks: tuple[Mapping[str, Any], ...]
    end: Mapping[str, Any] | None
    halt: Mapping[str, Any] | None = None
    nodes: tuple[Mapping[str, Any], ...] = field(default=())
    warnings: tuple[str, ...] = ()

    @property
    def last_tick(self) -> int:
        """The last tick the recording knows of (0 when the tree never ticked)."""
        last = int(self.ticks[-1]["tick"]) if self.ticks else 0
        if self.end is not None:
            last = max(last, int(self.end["ticks"]))
        return last

    def statuses_at(self, tick: int) -> dict[str, str]:
        """Each node's status as it stood after ``tick``."""
        statuses = {node["id"]: "INVALID" for node in self.nodes}
        for record in self.ticks:
            if record["tick"] > tick:
                break
            for change in record.get("changes", []):
                statuses[change["id"]] = change["status"]
        return statuses

    def feedback_at(self, tick: int) -> dict[str, str]:
        """Each node's last feedback message up to ``tick``."""
        feedback: dict[str, str] = {}
        for record in self.ticks:
            if record["tick"] > tick:
                break
            feedback.update(record.get("feedback", {}))
        return feedback

    def visited_at(self, tick: int) -> tuple[list[str], list[str]] | None:
        """The nodes visited on ``tick`` and on the tick before (None: not recorded)."""
        if self.header.get("version", 1) < 2:
            return None
        now: list[str] = []
        before: list[str] = []
        for record in self.ticks:
            if record["tick"] == tick:
                now = list(record.get("visited", []))
            elif record["tick"] == tick - 1:
                before = list(record.get("visited", []))
            elif record["tick"] > tick:
                break
        return now, before
