"""Quantities written with a unit in tree files: ``margin_m: 4 mm`` means 0.004 m.

A parameter declares its SI unit; a tree may give a bare number (in that unit) or a string
"<number> <unit>" in any unit of the same dimension, which is converted at load time.
"""

from __future__ import annotations

import math
import re

#: unit -> (dimension, factor to the SI unit of that dimension)
UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0),
    "cm": ("length", 0.01),
    "mm": ("length", 0.001),
    "s": ("time", 1.0),
    "ms": ("time", 0.001),
    "min": ("time", 60.0),
    "rad": ("angle", 1.0),
    "deg": ("angle", math.pi / 180.0),
    "m/s": ("speed", 1.0),
    "mm/s": ("speed", 0.001),
    "rad/s": ("angular speed", 1.0),
    "deg/s": ("angular speed", math.pi / 180.0),
    "Hz": ("frequency", 1.0),
    "N": ("force", 1.0),
    "kg": ("mass", 1.0),
    "g": ("mass", 0.001),
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/]+)\s*$")


def parse_quantity(text: str, unit: str) -> tuple[float | None, str]:
    """Convert "<number> <unit>" to ``unit``; returns (value, "") or (None, error)."""
    match = _QUANTITY.match(text)
    if match is None:
        return None, ""
    number, given = float(match.group(1)), match.group(2)
    if given not in UNITS:
        return None, f"unknown unit {given!r} (known: {', '.join(UNITS)})"
    if unit not in UNITS:
        return None, f"this parameter takes a plain number in {unit or 'no unit'}"
    given_dim, given_factor = UNITS[given]
    want_dim, want_factor = UNITS[unit]
    if given_dim != want_dim:
        return (
            None,
            f"wrong unit: {given!r} is a {given_dim}, this parameter is a {want_dim} in {unit}",
        )
    return number * given_factor / want_factor, ""
