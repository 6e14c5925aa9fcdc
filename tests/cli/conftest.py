"""Run the `bookbot` command in a subprocess, as a user would."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
Bookbot = Callable[..., subprocess.CompletedProcess[str]]


def bookbot_command() -> list[str]:
    return [sys.executable, "-m", "bookbot_bt.cli"]


@pytest.fixture
def bookbot(tmp_path: Path) -> Bookbot:
    """``bookbot("validate", "x")`` -> the completed process (text, 120 s limit)."""

    def run(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
        full_env = {**os.environ, **(env or {})}
        return subprocess.run(
            [*bookbot_command(), *args],
            capture_output=True,
            text=True,
            timeout=120,
            cwd=tmp_path,
            env=full_env,
            check=False,
        )

    return run
