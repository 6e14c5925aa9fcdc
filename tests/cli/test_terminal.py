"""On a terminal the run is a live tree redrawn in place; --realtime paces the clock."""

from __future__ import annotations

import os
import pty
import subprocess
import time
from pathlib import Path

from tests.cli.conftest import bookbot_command


def test_live_view_on_a_terminal(tmp_path: Path) -> None:
    tree = tmp_path / "live.yaml"
    tree.write_text("tree: live\nroot:\n  sequence: [{wait: {name: Pause, seconds: 0.3}}]\n")
    leader, follower = pty.openpty()
    process = subprocess.Popen(
        [*bookbot_command(), "run", str(tree), "--realtime", "--rate", "10"],
        stdout=follower,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
    )
    os.close(follower)
    chunks = []
    while True:
        try:
            data = os.read(leader, 4096)
        except OSError:  # the follower side closed: the process has ended
            break
        if not data:
            break
        chunks.append(data)
    process.wait(timeout=60)
    os.close(leader)
    screen = b"".join(chunks).decode()
    assert process.returncode == 0
    assert "\x1b[" in screen  # redrawn in place with cursor movements
    assert "Pause" in screen and "s left" in screen  # the running skill's feedback
    assert "live: SUCCESS in 4 ticks" in screen


def test_realtime_paces_the_simulated_clock(tmp_path: Path) -> None:
    tree = tmp_path / "paced.yaml"
    tree.write_text("tree: paced\nroot: {wait: {seconds: 1.0}}\n")
    start = time.monotonic()
    result = subprocess.run(
        [*bookbot_command(), "run", str(tree), "--realtime", "--quiet"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    elapsed = time.monotonic() - start
    assert result.returncode == 0
    assert elapsed >= 1.0  # a lower bound: the wall clock was waited for, not skipped
    assert "clock 1.00 s, wall 1." in result.stdout
