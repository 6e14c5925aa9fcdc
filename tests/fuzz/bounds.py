"""What every fuzzed call must respect: its own error type or success, 2 s, 200 MB."""

from __future__ import annotations

import os
import time
import tracemalloc
from collections.abc import Callable
from datetime import timedelta
from typing import Any, TypeVar

from hypothesis import HealthCheck, settings

T = TypeVar("T")

MAX_SECONDS = 2.0
MAX_BYTES = 200 * 1024 * 1024

#: BOOKBOT_FUZZ_EXAMPLES=5000 makes a long, random local hunt; without it the examples are
#: deterministic (the same on every CI run) and the whole suite stays well under two minutes.
EXAMPLES = os.environ.get("BOOKBOT_FUZZ_EXAMPLES")
#: No example database on disk.
FUZZ = settings(
    max_examples=int(EXAMPLES) if EXAMPLES else 100,
    derandomize=EXAMPLES is None,
    database=None,
    deadline=timedelta(seconds=MAX_SECONDS),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def bounded(call: Callable[[], T], allowed: tuple[type[BaseException], ...]) -> T | None:
    """Run ``call``; an ``allowed`` error is fine (None), anything else fails the test, and
    so does a call over `MAX_SECONDS` or one that allocates more than `MAX_BYTES` at peak."""
    tracemalloc.start()
    start = time.monotonic()
    result: Any = None
    try:
        result = call()
    except allowed:
        result = None
    finally:
        elapsed_s = time.monotonic() - start
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert elapsed_s <= MAX_SECONDS, f"took {elapsed_s:.2f} s"
    assert peak <= MAX_BYTES, f"allocated {peak / 1e6:.0f} MB at peak"
    return result  # type: ignore[no-any-return]
