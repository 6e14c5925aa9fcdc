"""Every sub-command, given hostile arguments, answers with a message and 0, 1 or 2: never a
traceback, never a hang. A new sub-command must be added to `CASES` (a test checks)."""

from __future__ import annotations

import argparse
import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from bookbot_bt.cli import build_parser, main
from tests.cli.conftest import bookbot_command

#: Placeholders in the cases, replaced by hostile files made per test.
BINARY, EMPTY, DIRECTORY, MISSING, HUGE_YAML = "@binary", "@empty", "@dir", "@missing", "@huge"

CASES: dict[str, list[list[str]]] = {
    "run": [
        ["run", BINARY],
        ["run", EMPTY],
        ["run", DIRECTORY],
        ["run", MISSING],
        ["run", HUGE_YAML],
        ["run", "demo", "--config", BINARY],
        ["run", "demo", "--config", DIRECTORY],
        ["run", "demo", "--param", "=", "--param", "attempts=nan"],
        ["run", "demo", "--param", "attempts=1e999"],
        ["run", "demo", "--rate", "nan"],
        ["run", "demo", "--timeout", "-1"],
        ["run", "demo", "--seed", "-1"],
        ["run", "demo", "--record", DIRECTORY],
        ["run", "\x00"],
    ],
    "validate": [["validate", BINARY], ["validate", EMPTY, DIRECTORY], ["validate", HUGE_YAML]],
    "show": [
        ["show", BINARY],
        ["show", "demo", "--format", "png", "-o", f"{MISSING}/x.png"],
        ["show", "demo", "-o", DIRECTORY],
        ["show", "demo", "--param", "nope=1"],
    ],
    "skills": [["skills", "no_such_skill"], ["skills", "\udcff"]],
    "schema": [["schema", "extra"]],
    "replay": [
        ["replay", BINARY],
        ["replay", EMPTY],
        ["replay", DIRECTORY],
        ["replay", MISSING],
        ["replay", EMPTY, "--at", "nan"],
    ],
    "perceive": [
        ["perceive", "--laser", BINARY],
        ["perceive", "--laser", DIRECTORY],
        ["perceive", "--laser", MISSING, "--sensor", BINARY],
        ["perceive", "--laser", BINARY, "--overlay", "out"],
        ["perceive", "--laser", BINARY, "--sensor", EMPTY],
    ],
    "calibrate camera": [
        ["calibrate", "camera", BINARY, "-o", f"{MISSING}/x.yaml"],
        ["calibrate", "camera", BINARY, "-o", "s.yaml", "--board", "99999x99999"],
        ["calibrate", "camera", BINARY, "-o", "s.yaml", "--square-mm", "inf"],
        ["calibrate", "camera", BINARY, DIRECTORY, "-o", "s.yaml", "--sensor", BINARY],
    ],
    "calibrate laser": [
        ["calibrate", "laser", BINARY, "--sensor", BINARY, "--distance-mm", "300"],
        ["calibrate", "laser", BINARY, "--sensor", MISSING, "--distance-mm", "300", "400"],
        ["calibrate", "laser", BINARY, "--sensor", EMPTY, "--distance-mm", "nan"],
    ],
    "robot show": [
        ["robot", "show", "--config", BINARY],
        ["robot", "show", "--config", DIRECTORY],
    ],
    "devices check": [
        ["devices", "check", "--config", BINARY],
        ["devices", "check", "--config", EMPTY],
        ["devices", "check", "--config", DIRECTORY],
        ["devices", "check", "--config", HUGE_YAML],
    ],
    "sim render": [
        ["sim", "render", "-o", BINARY],
        ["sim", "render", "-o", "out", "--config", BINARY],
        ["sim", "render", "-o", "out", "--y-m", "nan"],
        ["sim", "render", "-o", "out", "--record", BINARY, "--at", "1"],
        ["sim", "render", "-o", "out", "--at", "-5"],
    ],
    "bench executive": [["bench", "executive", "--no-such-option"]],
    "bench perception": [["bench", "perception", "--no-such-option"]],
    "bench kinematics": [["bench", "kinematics", "--no-such-option"]],
    "bench drivers": [["bench", "drivers", "--no-such-option"]],
    "bench fetch_book": [["bench", "fetch_book", "--no-such-option"]],
    "bench serve": [["bench", "serve", "--no-such-option"]],
    "catalogue import": [["catalogue", "import", BINARY], ["catalogue", "import", DIRECTORY]],
    "catalogue export": [["catalogue", "export", "--seed", "nan"]],
    "serve": [],  # run in a subprocess below: a serve that starts would not return
}
SERVE_CASES = [
    ["serve", "--rate", "nan"],
    ["serve", "--port", "-5"],
    ["serve", "--config", BINARY],
    ["serve", "--db", f"{MISSING}/x.db"],
]


def leaf_commands(parser: argparse.ArgumentParser, prefix: str = "") -> Iterator[str]:
    """Every runnable sub-command path of the parser ("calibrate camera", "run"...)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                path = f"{prefix} {name}".strip()
                children = list(leaf_commands(sub, path))
                yield from children or [path]


@pytest.fixture
def hostile(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, str]:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "binary.bin").write_bytes(bytes(range(256)) * 8)
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "dir").mkdir()
    (tmp_path / "huge.yaml").write_text("tree: huge\nroot: {success: {}}\n# " + "x" * 400_000)
    return {
        BINARY: str(tmp_path / "binary.bin"),
        EMPTY: str(tmp_path / "empty.yaml"),
        DIRECTORY: str(tmp_path / "dir"),
        MISSING: str(tmp_path / "missing"),
        HUGE_YAML: str(tmp_path / "huge.yaml"),
    }


def fill(argv: list[str], files: dict[str, str]) -> list[str]:
    out = []
    for arg in argv:
        for placeholder, path in files.items():
            arg = arg.replace(placeholder, path)
        out.append(arg)
    return out


def test_every_sub_command_has_hostile_cases() -> None:
    assert sorted(leaf_commands(build_parser())) == sorted(CASES)


@pytest.mark.parametrize("command", sorted(CASES))
def test_hostile_arguments_end_in_a_message_not_a_traceback(
    command: str, hostile: dict[str, str], capsys: pytest.CaptureFixture[str]
) -> None:
    words = command.split()
    for argv in [[*words, "--no-such-option"], [*words, "--help"], *CASES[command]]:
        argv = fill(argv, hostile)
        try:
            status = main(argv)
        except SystemExit as done:  # argparse: --help (0) and usage errors (2)
            status = int(done.code or 0)
        captured = capsys.readouterr()
        assert status in (0, 1, 2), (argv, status, captured.err[-2000:])
        assert "Traceback" not in captured.err, (argv, captured.err[-2000:])
        if status == 2:
            assert captured.err.strip(), (argv, "exit 2 without a message")


@pytest.mark.parametrize("argv", SERVE_CASES, ids=lambda argv: " ".join(argv[1:]))
def test_hostile_serve_arguments_exit_2_before_serving(
    argv: list[str], hostile: dict[str, str], tmp_path: Path
) -> None:
    done = subprocess.run(
        [*bookbot_command(), *fill(argv, hostile)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])},
        check=False,
    )
    assert done.returncode in (1, 2), (argv, done.returncode, done.stderr[-2000:])
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
