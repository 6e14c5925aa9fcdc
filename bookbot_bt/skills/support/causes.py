"""Why an attempt failed, as one word the recovery subtree branches on.

The skill that notices a failure names its cause on the blackboard (``CAUSE_KEY``) before
it fails; the `Recover` branch of `trees/fetch_book.yaml` picks the recovery for it with
`check` nodes. A
book that proved not to be the target (the fingers held another width) is remembered
(``REJECTED_KEY``) so that the next attempt does not take it again.
"""

from __future__ import annotations

from typing import Any

from bookbot_bt.skills.support.steps import SkillFailed

#: Blackboard key of the present attempt's failure cause ("" while none).
CAUSE_KEY = "/fetch/cause"

#: Blackboard key of the previous attempt's cause (scan_shelf keeps it when an attempt starts).
LAST_CAUSE_KEY = "/fetch/last_cause"

#: Blackboard key of the books that proved not to be the target (ShelfBook, shelf frame).
REJECTED_KEY = "/target/rejected"

#: The causes, and what each means.
CAUSES = {
    "stall": "a finger landed on a spine during the swing-down (load, stall or joint error)",
    "empty": "the fingers closed on nothing: the book was pushed back or missed",
    "wrong_width": "the fingers hold another width: a neighbour, a stack, or another book",
    "dropped": "the book slipped out of the fingers off the board: it fell",
    "still_there": "the target still stands on the shelf after the extraction",
    "unverified": "the looks after the extraction gave no evidence of what came out",
    "lost": "the target is not where the scan saw it (pushed, or two books seen as one)",
    "tipped": "a look after the failure found a book around the target tipped over",
}

#: The keys a skill that names causes writes (specs add them).
CAUSE_WRITES = {CAUSE_KEY: "why the attempt failed (skills.support.causes.CAUSES)"}


def fail(skill: Any, cause: str, message: str) -> SkillFailed:
    """Name ``cause`` on the blackboard and return the error to raise."""
    if cause not in CAUSES:
        raise ValueError(f"unknown failure cause {cause!r} (one of {', '.join(CAUSES)})")
    skill.write(CAUSE_KEY, cause)
    return SkillFailed(message)


def reject(skill: Any, book: Any) -> None:
    """Remember that ``book`` is not the target."""
    skill.write(REJECTED_KEY, (*tuple(skill.read(REJECTED_KEY, ()) or ()), book))
