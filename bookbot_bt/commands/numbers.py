"""Checked numbers for command-line options: finite, within a stated range (docs/cli.md).

``type=finite(0, 1000, low_open=True)`` makes argparse refuse ``nan``, ``inf``, ``1e308``
and anything outside the range with exit status 2 and a message naming the option:

    bookbot run: error: argument --rate: must be in (0, 1000], got nan
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


def _interval(low: float, high: float, low_open: bool) -> str:
    return f"{'(' if low_open else '['}{low:g}, {high:g}]"


def finite(low: float, high: float, *, low_open: bool = False) -> Callable[[str], float]:
    """An argparse ``type``: a finite real number in [low, high] (or (low, high])."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        below = value <= low if low_open else value < low
        if not math.isfinite(value) or below or value > high:
            raise argparse.ArgumentTypeError(
                f"must be in {_interval(low, high, low_open)}, got {text}"
            )
        return value

    parse.__name__ = "number"  # argparse names the type in its messages
    return parse


def whole(low: int, high: int) -> Callable[[str], int]:
    """An argparse ``type``: an integer in [low, high]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low}, {high}], got {text}")
        return value

    parse.__name__ = "integer"
    return parse


#: Limits shared by the commands (docs/cli.md lists them).
MAX_RATE_HZ = 1000.0
MAX_TIMEOUT_S = 1e7  # about 116 days of clock time
MAX_SEED = 2**32 - 1
