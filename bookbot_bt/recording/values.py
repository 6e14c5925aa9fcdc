"""What every recording shares: its format name and version, its error, JSON-safe values."""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping
from importlib import metadata
from typing import Any

from bookbot_bt.errors import BookbotError

FORMAT = "bookbot-recording"
#: 2 added each node's settings and class to the header and `visited` to each tick.
VERSION = 2
#: Arrays with more elements than this are written as {shape, dtype, min, max}.
MAX_ARRAY_ELEMENTS = 16
PACKAGES = (
    "bookbot-bt",
    "py_trees",
    "numpy",
    "opencv-python-headless",
    "pin",
    "pyserial",
    "PyYAML",
)


class RecordingError(BookbotError):
    """A recording cannot be read or written: not one, a newer version, a broken line."""


def package_versions() -> dict[str, str]:
    """Installed versions of the packages a run depends on."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def to_json(value: Any, depth: int = 0) -> Any:
    """A JSON-safe copy of ``value``; arrays over MAX_ARRAY_ELEMENTS are summarised."""
    if depth > 8:
        return repr(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, enum.Enum):
        return value.name
    shape = getattr(value, "shape", None)
    dtype = getattr(value, "dtype", None)
    if shape is not None and dtype is not None and hasattr(value, "tolist"):
        size = int(getattr(value, "size", 0))
        if size <= MAX_ARRAY_ELEMENTS:
            return to_json(value.tolist(), depth + 1)
        summary: dict[str, Any] = {"array": list(shape), "dtype": str(dtype)}
        if dtype.kind in "biuf" and size:
            summary["min"] = float(value.min())
            summary["max"] = float(value.max())
        return summary
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
        return {"type": type(value).__name__, **to_json(fields, depth + 1)}
    if isinstance(value, Mapping):
        return {str(key): to_json(item, depth + 1) for key, item in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        items = list(value)
        if len(items) > 200:
            return {"list": len(items), "first": [to_json(v, depth + 1) for v in items[:3]]}
        return [to_json(item, depth + 1) for item in items]
    return repr(value)
