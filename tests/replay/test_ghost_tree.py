"""The tree a replay redraws at any tick is the tree the run drew at that tick."""

from __future__ import annotations

import io
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import py_trees
import pytest

from bookbot_bt.display import dot_graph
from bookbot_bt.loader import available_trees
from bookbot_bt.recording import RecordingError, read_recording
from bookbot_bt.replay import ghost_tree
from bookbot_bt.runner import RunOptions, run_tree

Drawing = tuple[str, str]  # (unicode text with statuses and visits, dot with colours)


@pytest.fixture
def live_drawings(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[Drawing]]:
    """Each tick of any run, drawn by py_trees from the live tree right after the tick."""
    drawings: list[Drawing] = []
    original = py_trees.trees.BehaviourTree.tick

    def tick(self: py_trees.trees.BehaviourTree, *args: Any, **kwargs: Any) -> None:
        if not any(isinstance(v, py_trees.visitors.SnapshotVisitor) for v in self.visitors):
            self.visitors.append(py_trees.visitors.SnapshotVisitor())
        original(self, *args, **kwargs)
        snapshot = next(
            v for v in self.visitors if isinstance(v, py_trees.visitors.SnapshotVisitor)
        )
        text = py_trees.display.unicode_tree(
            self.root,
            show_status=True,
            visited=snapshot.visited,
            previously_visited=snapshot.previously_visited,
        )
        statuses = {str(node.id): node.status.name for node in self.root.iterate()}
        drawings.append((str(text), dot_graph(self.root, statuses=statuses).to_string()))

    monkeypatch.setattr(py_trees.trees.BehaviourTree, "tick", tick)
    yield drawings


def assert_replay_draws_the_run(record: Path, drawings: list[Drawing]) -> None:
    recording = read_recording(record)
    assert drawings and recording.last_tick == len(drawings)
    for tick, (text, dot) in enumerate(drawings, start=1):
        ghost = ghost_tree(recording, tick)
        assert ghost.text() == text, f"tick {tick}"
        assert ghost.dot().to_string() == dot, f"tick {tick}"


SETTINGS_TREE = """
tree: settings
root:
  sequence:
    memory: true
    children:
      - parallel:
          policy: one
          children:
            - wait: {seconds: 0.3}
            - running: {}
      - selector:
          memory: true
          children:
            - retry: {attempts: 2, child: {failure: {}}}
            - repeat: {times: 2, child: {success: {}}}
      - timeout: {seconds: 5, child: {invert: {child: {failure: {}}}}}
      - force_success: {child: {failure: {}}}
"""


def test_settings_survive_the_round_trip(tmp_path: Path, live_drawings: list[Drawing]) -> None:
    tree = tmp_path / "settings.yaml"
    tree.write_text(textwrap.dedent(SETTINGS_TREE))
    record = tmp_path / "settings.jsonl"
    result = run_tree(
        str(tree), options=RunOptions(display="quiet", record=record, rate_hz=10, max_ticks=100)
    )
    assert result.exit_code == 0
    assert_replay_draws_the_run(record, live_drawings)
    ghost = ghost_tree(read_recording(record), 1)
    parallel = ghost.root.children[0]
    assert isinstance(parallel, py_trees.composites.Parallel)
    assert isinstance(parallel.policy, py_trees.common.ParallelPolicy.SuccessOnOne)
    selector = ghost.root.children[1]
    assert isinstance(selector, py_trees.composites.Selector) and selector.memory


@pytest.mark.parametrize("name", sorted(available_trees()))
def test_every_shipped_tree_replays_as_it_ran(
    name: str, tmp_path: Path, live_drawings: list[Drawing]
) -> None:
    record = tmp_path / f"{name}.jsonl"
    options = RunOptions(display="quiet", stream=io.StringIO(), record=record, max_ticks=30)
    run_tree(name, options=options)
    assert_replay_draws_the_run(record, live_drawings)


def test_a_tick_out_of_range_is_an_error(tmp_path: Path) -> None:
    tree = tmp_path / "short.yaml"
    tree.write_text("tree: short\nroot: {wait: {seconds: 0.1}}\n")
    record = tmp_path / "short.jsonl"
    run_tree(str(tree), options=RunOptions(display="quiet", record=record, rate_hz=10))
    recording = read_recording(record)
    ghost_tree(recording, 0)  # before the first tick: every node INVALID
    ghost_tree(recording, 2)
    for tick in (-1, 3, 10**9):
        with pytest.raises(RecordingError, match=f"--at {tick}: the recording has ticks 0 to 2"):
            ghost_tree(recording, tick)
