"""SIGINT and SIGTERM halt the tree (terminate() runs), then the run exits 130."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.cli.conftest import bookbot_command

TREE = """tree: forever
root:
  sequence:
    name: Top
    children:
      - running: {name: Hold}
"""


def wait_for_first_tick(record: Path, process: subprocess.Popen[str]) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if record.exists() and '"type":"tick"' in record.read_text():
            return
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    process.kill()
    raise AssertionError("the run never ticked")


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_halts_tree_then_exits_130(tmp_path: Path, signum: signal.Signals) -> None:
    tree = tmp_path / "forever.yaml"
    tree.write_text(TREE)
    record = tmp_path / "run.jsonl"
    process = subprocess.Popen(
        [*bookbot_command(), "run", str(tree), "--realtime", "--record", str(record)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    wait_for_first_tick(record, process)
    process.send_signal(signum)
    time.sleep(0.02)
    process.send_signal(signal.SIGINT)  # a second signal must not skip the safe stop
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "Hold: preempted, terminate() ran" in stderr
    assert "forever: INTERRUPTED" in stdout
    lines = [json.loads(line) for line in record.read_text().splitlines()]
    halt = next(line for line in lines if line["type"] == "halt")
    assert halt["running"] == ["Hold"]
    assert signal.Signals(signum).name in halt["reason"]
    assert lines[-1]["type"] == "end" and lines[-1]["result"] == "INTERRUPTED"
