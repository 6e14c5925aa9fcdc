"""Helpers: write tree files into a temporary directory."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

TreeWriter = Callable[[str, str], Path]


@pytest.fixture
def write_tree(tmp_path: Path) -> TreeWriter:
    """``write_tree(name, yaml_text)`` -> the file's path (text is dedented)."""

    def write(name: str, text: str) -> Path:
        path = tmp_path / f"{name}.yaml"
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return path

    return write
