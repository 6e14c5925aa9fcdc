"""What every fuzzed call must respect: its own error type or success, 2 s, 200 MB."""

from __future__ import annotations

import os
import resource
import time
from collections.abc import Callable
from typing import Any, TypeVar

from hypothesis import HealthCheck, settings

T = TypeVar("T")

MAX_SECONDS = 2.0
MAX_BYTES = 200 * 1024 * 1024

#: BOOKBOT_FUZZ_EXAMPLES=5000 makes a long, random local hunt; without it the examples are
#: deterministic (the same on every CI run) and the whole suite stays well under two minutes.
EXAMPLES = os.environ.get("BOOKBOT_FUZZ_EXAMPLES")
#: No example database on disk; time is checked by `bounded` (Hypothesis's own deadline
#: calls a slow first run on a loaded machine "flaky").
FUZZ = settings(
    max_examples=int(EXAMPLES) if EXAMPLES else 100,
    derandomize=EXAMPLES is None,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def _peak_rss_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: kilobytes


#: The process's peak before any fuzzed call: a call that allocates 200 MB lifts it past.
_BASELINE = _peak_rss_bytes()


def _timed(call: Callable[[], T], allowed: tuple[type[BaseException], ...]) -> tuple[Any, float]:
    start = time.monotonic()
    try:
        result: Any = call()
    except allowed:
        result = None
    return result, time.monotonic() - start


def bounded(call: Callable[[], T], allowed: tuple[type[BaseException], ...]) -> T | None:
    """Run ``call``; an ``allowed`` error is fine (None), anything else fails the test, and
    so does a call over `MAX_SECONDS` twice running (once may be the machine's load) or one
    that lifts the process's peak memory `MAX_BYTES` above where the suite started."""
    result, elapsed_s = _timed(call, allowed)
    if elapsed_s > MAX_SECONDS:
        result, elapsed_s = _timed(call, allowed)
    assert elapsed_s <= MAX_SECONDS, f"took {elapsed_s:.2f} s (twice over {MAX_SECONDS} s)"
    grown = _peak_rss_bytes() - _BASELINE
    assert grown <= MAX_BYTES, f"the peak memory grew by {grown / 1e6:.0f} MB"
    return result  # type: ignore[no-any-return]
