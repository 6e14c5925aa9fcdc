"""A broken stdout never stops the robot: the run goes on, is recorded, exits with its status."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from tests.cli.conftest import bookbot_command

#: Long enough to print many change lines; one tree ends well, one fails at the end.
TREES = {
    0: "tree: chatty\nroot: {repeat: {times: 40, child: {wait: {seconds: 0.1}}}}\n",
    1: "tree: chatty\nroot:\n  sequence:\n"
    "    - repeat: {times: 40, child: {wait: {seconds: 0.1}}}\n"
    "    - failure: {reason: no book}\n",
}


def last_record(path: Path) -> dict[str, object]:
    record: dict[str, object] = json.loads(path.read_text().splitlines()[-1])
    return record


@pytest.mark.parametrize("status", [0, 1])
def test_a_reader_that_goes_away(tmp_path: Path, status: int) -> None:
    tree = tmp_path / "chatty.yaml"
    tree.write_text(TREES[status])
    record = tmp_path / "run.jsonl"
    process = subprocess.Popen(
        [*bookbot_command(), "run", str(tree), "--rate", "10", "--record", str(record)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    assert process.stdout is not None and process.stderr is not None
    process.stdout.readline()  # like `| head -1`: read a line, then close the pipe
    process.stdout.close()
    stderr = process.stderr.read().decode()
    assert process.wait(timeout=120) == status, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr
    end = last_record(record)
    assert end["type"] == "end" and end["exit_code"] == status and end["ticks"] == 80


@pytest.mark.parametrize("where", ["closed", "/dev/full"])
def test_a_closed_or_full_stdout(tmp_path: Path, where: str) -> None:
    tree = tmp_path / "chatty.yaml"
    tree.write_text(TREES[1])
    record = tmp_path / "run.jsonl"
    command = [*bookbot_command(), "run", str(tree), "--rate", "10", "--record", str(record)]
    if where == "closed":
        result = subprocess.run(
            ["sh", "-c", '"$@" >&-', "sh", *command],
            capture_output=True,
            text=True,
            cwd=tmp_path,
            timeout=120,
            check=False,
        )
    else:
        with open(where, "w") as full:
            result = subprocess.run(
                command,
                stdout=full,
                stderr=subprocess.PIPE,
                text=True,
                cwd=tmp_path,
                timeout=120,
                check=False,
            )
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr and "Exception ignored" not in result.stderr
    end = last_record(record)
    assert end["result"] == "FAILURE" and end["ticks"] == 80
