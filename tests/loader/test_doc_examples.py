"""Every example tree of docs/trees.md loads, fits the schema, lints and runs as it says.

A YAML block of that page is a whole tree file; a trailing comment `# outcome: STATUS` gives
what a run ends with (RUNNING: still running after 400 ticks), `# lint: RULE, ...` the
linter's findings (none when absent). Blocks are written side by side, so that examples can
call each other as subtrees.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import jsonschema
import pytest
import yaml

from bookbot_bt.loader import check_tree
from bookbot_bt.loader.lint import lint_tree
from bookbot_bt.registry import load_registry
from bookbot_bt.runner import RunOptions, run_tree
from bookbot_bt.schema import tree_schema

DOC = Path(__file__).resolve().parents[2] / "docs" / "trees.md"
BLOCKS = re.findall(r"```yaml\n(.*?)```", DOC.read_text(), flags=re.S)
NAMES = [block.split("\n", 1)[0].removeprefix("tree: ").split("#")[0].strip() for block in BLOCKS]


def expected(block: str, what: str) -> list[str]:
    match = re.search(rf"^# {what}: (.*)$", block, flags=re.M)
    return [item.strip().split()[0] for item in match.group(1).split(",")] if match else []


@pytest.fixture(scope="module")
def examples(tmp_path_factory: pytest.TempPathFactory) -> Path:
    directory = tmp_path_factory.mktemp("doc_examples")
    for name, block in zip(NAMES, BLOCKS, strict=True):
        (directory / f"{name}.yaml").write_text(block)
    return directory


def test_every_yaml_block_is_a_whole_tree() -> None:
    assert len(BLOCKS) >= 8
    assert all(block.startswith("tree: ") for block in BLOCKS), "a block is not a tree file"
    assert len(set(NAMES)) == len(NAMES)


@pytest.mark.parametrize(("name", "block"), list(zip(NAMES, BLOCKS, strict=True)), ids=NAMES)
def test_example(examples: Path, name: str, block: str) -> None:
    path = examples / f"{name}.yaml"
    tree = check_tree(str(path))
    jsonschema.validate(yaml.safe_load(block), tree_schema(load_registry()))
    assert [f.rule for f in lint_tree(tree, load_registry())] == expected(block, "lint")
    (outcome,) = expected(block, "outcome") or ["none"]
    if outcome == "none":
        return
    options = RunOptions(display="quiet", stream=io.StringIO(), max_ticks=400, rate_hz=20)
    result = run_tree(str(path), options=options)
    assert result.outcome == {"RUNNING": "TIMEOUT"}.get(outcome, outcome), result.reason
