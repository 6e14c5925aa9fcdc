"""Output paths checked before any work is done (docs/cli.md, Output files).

A command that would compute for a minute and then fail to write its result checks the
output first: the directory must exist and be writable, a file must not be a directory,
and its extension must be one the writer knows.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from bookbot_bt.errors import BookbotError


class OutputError(BookbotError):
    """An output path that cannot be written; the message names it."""


def check_output_file(path: str | Path, extensions: Iterable[str] = ()) -> Path:
    """``path`` as a `Path` once it can be written; `OutputError` naming it otherwise.

    ``extensions`` (``(".png", ".jpg")``), when given, are the suffixes the writer knows.
    """
    file = Path(path)
    allowed = tuple(extensions)
    if allowed and file.suffix.lower() not in allowed:
        raise OutputError(f"{file}: expected a file name ending in {', '.join(allowed)}")
    if file.is_dir():
        raise OutputError(f"{file}: is a directory, expected a file")
    parent = file.parent if str(file.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{file}: no such directory {parent}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{file}: the directory {parent} cannot be written")
    if file.exists() and not os.access(file, os.W_OK):
        raise OutputError(f"{file}: cannot be written")
    return file


def check_output_dir(path: str | Path) -> Path:
    """A directory to write into (created, parents too, when missing); `OutputError` if not."""
    directory = Path(path)
    if directory.exists() and not directory.is_dir():
        raise OutputError(f"{directory}: exists and is not a directory")
    if not directory.exists():
        try:
            directory.mkdir(parents=True)
        except OSError as error:
            raise OutputError(f"{directory}: cannot create it ({error.strerror})") from error
    if not os.access(directory, os.W_OK | os.X_OK):
        raise OutputError(f"{directory}: cannot be written")
    return directory
