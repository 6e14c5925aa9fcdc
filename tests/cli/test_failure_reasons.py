"""A failed run's summary names the root cause, not a decorator's bookkeeping."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from bookbot_bt.runner import EXIT_FAILURE, RunOptions, run_tree

RETRIED_CHECK = """tree: seen
root:
  retry:
    attempts: 3
    child:
      check: {name: Books seen, key: /shelf/books, equals: 3}
"""
RETRIED_FAILURE = """tree: none
root:
  retry:
    attempts: 2
    child:
      sequence:
        children:
          - success: {}
          - failure: {reason: no books on the blackboard}
"""


@pytest.mark.parametrize(
    ("text", "cause"),
    [
        (RETRIED_CHECK, "Books seen: /shelf/books is not set"),
        (RETRIED_FAILURE, "no books on the blackboard"),
    ],
)
def test_the_summary_names_the_root_cause(tmp_path: Path, text: str, cause: str) -> None:
    tree = tmp_path / f"{text.split()[1]}.yaml"
    tree.write_text(text)
    result = run_tree(str(tree), {}, RunOptions(display="quiet", stream=io.StringIO()))
    assert result.exit_code == EXIT_FAILURE
    assert cause in result.reason and "final failure" not in result.summary()
    assert cause in result.summary()
