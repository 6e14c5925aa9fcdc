"""The loader's errors: every problem in a file at once, each as `FILE:LINE:COLUMN: message`."""

from __future__ import annotations

from dataclasses import dataclass

from bookbot_bt.errors import BookbotError
from bookbot_bt.loader.yamlpos import Position


@dataclass(frozen=True)
class Problem:
    """One problem at one place."""

    pos: Position
    message: str

    def __str__(self) -> str:
        return f"{self.pos}: {self.message}"


class TreeLoadError(BookbotError):
    """A tree (or a subtree it includes) does not load; ``problems`` lists every one."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = tuple(dict.fromkeys(problems))  # a subtree used twice reports once
        super().__init__("\n".join(str(problem) for problem in problems))


def did_you_mean(names: list[str]) -> str:
    """' (did you mean a, b?)' or ''."""
    return f" (did you mean {', '.join(names)}?)" if names else ""
