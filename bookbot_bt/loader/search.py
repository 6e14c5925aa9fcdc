"""Where trees are found by name: ``BOOKBOT_TREES`` first, then the project's ``trees/``."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import bookbot_bt

TREES_ENV = "BOOKBOT_TREES"
LOGGER = logging.getLogger("bookbot.loader")
_said: set[str] = set()


def _warn_once(message: str) -> None:
    """Log ``message`` as a warning the first time only (a lookup runs many times)."""
    if message not in _said:
        _said.add(message)
        LOGGER.warning("%s", message)


def project_trees_dir() -> Path:
    """The shipped trees: inside the package in a wheel, at the top level in a checkout."""
    package_dir = Path(bookbot_bt.__file__).resolve().parent
    for candidate in (package_dir / "trees", package_dir.parent / "trees"):
        if candidate.is_dir():
            return candidate
    return package_dir.parent / "trees"


def search_dirs(near: Path | None = None) -> list[Path]:
    """Directories searched for a tree name, in order."""
    dirs: list[Path] = []
    if near is not None:
        dirs.append(near)
    for entry in os.environ.get(TREES_ENV, "").split(os.pathsep):
        if entry:
            dirs.append(Path(entry).expanduser())
    dirs.append(project_trees_dir())
    unique: list[Path] = []
    for directory in dirs:
        if directory not in unique:
            unique.append(directory)
    return unique


def is_path(name: str) -> bool:
    """Whether ``name`` is a path to a file rather than a tree name."""
    return name.endswith((".yaml", ".yml")) or os.sep in name or "/" in name


def find_tree(name: str, near: Path | None = None) -> Path | None:
    """The file of tree ``name`` (or the path itself), None when there is none."""
    if is_path(name):
        path = Path(name).expanduser()
        if not path.is_absolute() and near is not None and (near / path).is_file():
            return (near / path).resolve()
        return path.resolve() if path.is_file() else None
    for entry in os.environ.get(TREES_ENV, "").split(os.pathsep):
        if entry and not Path(entry).expanduser().is_dir():
            _warn_once(f"{TREES_ENV}: no such directory {entry}")
    found = [
        candidate.resolve()
        for directory in search_dirs(near)
        for suffix in (".yaml", ".yml")
        if (candidate := directory / f"{name}{suffix}").is_file()
    ]
    unique = list(dict.fromkeys(found))
    if len(unique) > 1:
        others = ", ".join(str(path) for path in unique[1:])
        _warn_once(f"tree {name!r} is found twice: {unique[0]} is used, not {others}")
    return unique[0] if unique else None


def available_trees(near: Path | None = None) -> dict[str, Path]:
    """Every tree name that can be found, with its file (the first found wins)."""
    found: dict[str, Path] = {}
    for directory in search_dirs(near):
        if not directory.is_dir():
            continue
        for file in sorted([*directory.glob("*.yaml"), *directory.glob("*.yml")]):
            found.setdefault(file.stem, file.resolve())
    return found
