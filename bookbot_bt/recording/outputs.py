"""Files a recording writes: never onto what the run reads, never outside where asked.

`check_record_target` runs before anything moves: `--record` refuses the tree file (and the
files it includes), the config and sensor files in use, and an existing file that is not a
recording, unless forced. `default_output` builds replay's output names from a sanitised
stem in the working directory, whatever a recording's header says.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from pathlib import Path

from bookbot_bt.recording.values import FORMAT, RecordingError

MCAP_MAGIC = b"\x89MCAP0\r\n"
FORMATS = {".mcap": "mcap"}  # any other extension: JSON lines


def record_format(path: str | Path) -> str:
    """ "mcap" for a name ending in .mcap, else "jsonl" (the default)."""
    return FORMATS.get(Path(path).suffix.lower(), "jsonl")


def check_record_target(
    path: str | Path, in_use: Iterable[tuple[str, Path]], *, force: bool = False
) -> Path:
    """The recording's path, checked; ``in_use`` pairs a role ("the tree") with a file.

    Raises:
        RecordingError: the path is a file the run reads, a directory, not a recording,
            or in a directory that does not exist.
    """
    target = Path(path)
    resolved = target.resolve()
    if not force:
        for role, used in in_use:
            if resolved == Path(used).resolve() or _same_file(target, Path(used)):
                raise RecordingError(
                    f"--record {target}: that is {role} of this run; recording there would "
                    f"destroy it (use another name, or --force)"
                )
    if target.is_dir():
        raise RecordingError(f"--record {target}: is a directory")
    if not resolved.parent.is_dir():
        raise RecordingError(f"--record {target}: directory {target.parent} does not exist")
    if not force and target.exists() and not is_recording(target):
        raise RecordingError(
            f"--record {target}: exists and is not a bookbot recording; not overwriting it "
            f"(use another name, or --force)"
        )
    return target


def _same_file(a: Path, b: Path) -> bool:
    """Whether two existing paths are one file (a hard link, a symbolic link)."""
    try:
        return a.exists() and b.exists() and a.samefile(b)
    except OSError:
        return False


def is_recording(path: Path) -> bool:
    """Whether ``path`` is empty or starts like a recording (either format)."""
    try:
        with path.open("rb") as file:
            start = file.read(64 * 1024)
    except OSError:
        return False
    if not start or start.startswith(MCAP_MAGIC):
        return True
    first = start.split(b"\n", 1)[0]
    try:
        header = json.loads(first)
    except ValueError:
        return False
    return isinstance(header, dict) and header.get("format") == FORMAT


def safe_stem(name: object, fallback: str = "recording") -> str:
    """A file stem from ``name`` with no directory part and only [A-Za-z0-9._-]."""
    text = str(name).replace("\\", "/").rsplit("/", 1)[-1]
    text = re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("._")
    return text[:80] or fallback


def default_output(name: object, suffix: str) -> Path:
    """``STEM.suffix`` in the working directory, STEM sanitised from ``name``."""
    return Path.cwd() / f"{safe_stem(name)}{suffix}"
