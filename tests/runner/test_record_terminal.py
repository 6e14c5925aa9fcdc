"""The live tree on a terminal: logs above it, never erased; a tall tree folded to the screen."""

from __future__ import annotations

import fcntl
import os
import pty
import struct
import subprocess
import termios
from pathlib import Path

import py_trees
import pyte

from bookbot_bt.terminal import fold, render, tree_rows
from tests.cli.conftest import bookbot_command

ROWS, COLUMNS = 24, 100


def tall_tree(path: Path, waits: int) -> Path:
    steps = [f"      - wait: {{name: Step {i}, seconds: 0.05}}" for i in range(waits)]
    steps.insert(0, "      - log: {message: first words}")
    steps.insert(waits // 2, "      - log: {message: halfway there, level: warning}")
    path.write_text("tree: tall\nroot:\n  sequence:\n    children:\n" + "\n".join(steps) + "\n")
    return path


def run_on_a_terminal(tree: Path) -> tuple[int, pyte.HistoryScreen]:
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", ROWS, COLUMNS, 0, 0))
    env = {**os.environ, "COLUMNS": str(COLUMNS), "LINES": str(ROWS), "TERM": "xterm"}
    process = subprocess.Popen(
        [*bookbot_command(), "run", str(tree), "--realtime", "--rate", "40"],
        stdout=follower,
        stderr=follower,
        stdin=subprocess.DEVNULL,
        env=env,
    )
    os.close(follower)
    screen = pyte.HistoryScreen(COLUMNS, ROWS, history=10_000)
    stream = pyte.ByteStream(screen)
    while True:
        try:
            data = os.read(leader, 65536)
        except OSError:  # the follower side closed: the process has ended
            break
        if not data:
            break
        stream.feed(data)
    os.close(leader)
    return process.wait(timeout=60), screen


def everything(screen: pyte.HistoryScreen) -> list[str]:
    def line_text(line: dict[int, pyte.screens.Char]) -> str:
        return "".join(line[x].data for x in sorted(line)).rstrip()

    history = [line_text(line) for line in screen.history.top]
    return history + [line.rstrip() for line in screen.display]


def test_logs_stay_above_a_tall_tree_that_is_folded(tmp_path: Path) -> None:
    status, screen = run_on_a_terminal(tall_tree(tmp_path / "tall.yaml", 40))
    lines = everything(screen)
    assert status == 0, "\n".join(lines)
    logs = [line for line in lines if line.startswith("bookbot.tree: ")]
    assert logs == ["bookbot.tree: first words", "bookbot.tree: halfway there"]  # kept, in order
    assert lines.index(logs[1]) < next(i for i, x in enumerate(lines) if x.startswith("tall  tick"))
    assert any("more" in line and "…" in line for line in lines)  # folded to the screen
    assert len(lines) < 2 * ROWS  # no flood of half-drawn trees in the scrollback
    assert any("tall: SUCCESS" in line for line in lines)


def make_tree(width: int, depth: int) -> py_trees.behaviour.Behaviour:
    root = py_trees.composites.Sequence("root", memory=True)
    parent = root
    for level in range(depth):
        children = [py_trees.behaviours.Success(f"leaf {level}.{i}") for i in range(width)]
        branch = py_trees.composites.Sequence(f"branch {level}", memory=True)
        parent.add_children([*children, branch])
        parent = branch
    parent.add_child(py_trees.behaviours.Running("deep worker"))
    return root


def test_folding_keeps_the_root_and_the_running_branch() -> None:
    root = make_tree(width=5, depth=6)
    for _ in range(8):
        root.tick_once()
    rows = tree_rows(root)
    assert len(rows) == 1 + 6 * 6 + 1
    for budget in (3, 8, 12, 20, 60):
        lines = fold(rows, budget)
        assert len(lines) <= budget
        shown = [line[1].name for line in lines if not isinstance(line, int)]
        hidden = sum(line for line in lines if isinstance(line, int))
        assert len(shown) + hidden == len(rows)
        if budget >= 3:
            assert {"root", "deep worker"} <= set(shown)
        if budget >= 15:  # root, six branches, the worker and a fold between each fit
            assert {"root", "deep worker", *(f"branch {i}" for i in range(6))} <= set(shown)
    assert fold(rows, 60) == [(depth, node) for depth, node, _ in rows]


def test_render_fits_the_width() -> None:
    root = make_tree(width=2, depth=2)
    root.tick_once()
    text = render(root, "tall  tick 1", height=5, width=20)
    assert all(len(line) <= 20 for line in text.plain.splitlines())
    assert len(text.plain.splitlines()) <= 5


def bookbot(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*bookbot_command(), *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
        check=False,
    )


def test_log_level_and_quiet(tmp_path: Path) -> None:
    tree = tmp_path / "talk.yaml"
    tree.write_text(
        "tree: talk\nroot:\n  sequence:\n    - log: {message: said at info}\n"
        "    - log: {message: said at warning, level: warning}\n"
    )
    plain = bookbot(tmp_path, "run", str(tree))
    assert "said at info" in plain.stderr and "said at warning" in plain.stderr
    warning = bookbot(tmp_path, "run", str(tree), "--log-level", "WARNING")
    assert "said at info" not in warning.stderr and "said at warning" in warning.stderr
    quiet = bookbot(tmp_path, "run", str(tree), "--quiet")
    assert quiet.stderr == "" and quiet.stdout.startswith("talk: SUCCESS")
    bad = bookbot(tmp_path, "run", str(tree), "--log-level", "loud")
    assert bad.returncode == 2 and "invalid choice" in bad.stderr


def test_help_and_shell_completion(tmp_path: Path) -> None:
    for command, words in (
        ("show", "Draw a tree without any robot"),
        ("validate", "Load each tree as `bookbot run` would"),
        ("replay", "Read a run's recording"),
    ):
        result = bookbot(tmp_path, command, "--help")
        assert result.returncode == 0 and words in result.stdout
    for shell in ("bash", "zsh"):
        script = bookbot(tmp_path, "--print-completion", shell)
        assert script.returncode == 0, script.stderr
        assert "replay" in script.stdout and "--foxglove" in script.stdout
    bash = bookbot(tmp_path, "--print-completion", "bash").stdout
    assert subprocess.run(["bash", "-n"], input=bash, text=True, check=False).returncode == 0
