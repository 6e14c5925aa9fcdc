"""A small real recording to read back, break and mutate."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from bookbot_bt.runner import RunOptions, run_tree

TREE = """\
tree: small
root:
  sequence:
    - set: {key: /count, value: 3}
    - wait: {name: Pause, seconds: 0.2}
"""


def record_small(directory: Path, name: str = "small.jsonl") -> Path:
    tree = directory / "small.yaml"
    tree.write_text(TREE)
    record = directory / name
    run_tree(
        str(tree),
        options=RunOptions(display="quiet", stream=io.StringIO(), record=record, rate_hz=10),
    )
    return record


@pytest.fixture
def small_recording(tmp_path: Path) -> Path:
    """The path of a finished JSON-lines recording of a 3-tick run."""
    return record_small(tmp_path)
