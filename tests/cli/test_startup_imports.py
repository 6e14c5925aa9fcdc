"""A command's start-up registers only that command: `bookbot validate` loads no bench code."""

from __future__ import annotations

import argparse
import subprocess
import sys

import pytest

from bookbot_bt.cli import COMMAND_MODULES, build_parser, main

PROBE = (
    "import sys\n"
    "from bookbot_bt import cli\n"
    "status = cli.main(sys.argv[1:])\n"
    "loaded = sorted(m for m in sys.modules if m.startswith('bookbot_bt.bench') or m == 'shtab')\n"
    "print(status, loaded)\n"
)


def probe(*args: str) -> str:
    result = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    return result.stdout.strip().splitlines()[-1]


def commands(parser: argparse.ArgumentParser) -> set[str]:
    """The sub-commands a parser knows."""
    (action,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return set(action.choices)


def test_validate_starts_without_the_other_commands_modules() -> None:
    assert probe("validate", "demo") == "0 []"


def test_help_still_lists_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in ("run", "validate", "bench", "serve"))
    assert commands(build_parser()) == set(COMMAND_MODULES)
    assert commands(build_parser(["validate", "x"])) == {"validate"}
    assert commands(build_parser(["--version"])) == set(COMMAND_MODULES)


def test_an_unknown_command_is_told_with_every_choice(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["valdate"]) == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'valdate'" in err and "validate" in err and "bench" in err


def test_completion_still_sees_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("shtab")
    assert main(["--print-completion", "bash"]) == 0
    assert "bench" in capsys.readouterr().out
