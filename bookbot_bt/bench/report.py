"""The fetch benchmark's figures: one result per suite and mode, and their table.

The main figures are over the clean trials; the trials with an injected fault give the
verify catch rate (faults that fired and did not end in an unnoticed failure, over the
faults that fired). Rates come with Wilson 95 % intervals.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

from bookbot_bt.bench.trial import TrialRecord

#: z of a two-sided 95 % interval.
Z95 = 1.959963984540054


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a rate (0, 1 when there are no trials)."""
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def percentile(values: Sequence[float], q: float) -> float | None:
    """The ``q`` quantile by linear interpolation (None for no values)."""
    if not values:
        return None
    ordered = sorted(values)
    k = (len(ordered) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def summarise(records: Sequence[TrialRecord]) -> dict[str, Any]:
    """The figures of one suite in one mode (the records share suite, world and mode)."""
    clean = [r for r in records if not r.fault]
    faulty = [r for r in records if r.fault]
    n = len(clean)
    wins = [r for r in clean if r.success]
    first = [r for r in wins if r.attempts <= 1]
    picks = [r.pick_time_s for r in wins if r.pick_time_s is not None]
    clock_picks = [r.clock_pick_s for r in wins if r.clock_pick_s is not None]
    fired = [r for r in faulty if r.fault_fired]
    caught = [r for r in fired if r.caught]
    low, high = wilson(len(wins), n)
    first_low, first_high = wilson(len(first), n)
    head = records[0] if records else None
    return {
        "suite": head.suite if head else "",
        "world": head.world if head else "",
        "verify": bool(head.verify) if head else True,
        "trials": n,
        "success_rate": _rate(len(wins), n),
        "success_ci95": [round(low, 4), round(high, 4)],
        "first_attempt_success_rate": _rate(len(first), n),
        "first_attempt_ci95": [round(first_low, 4), round(first_high, 4)],
        "unnoticed_failures": sum(1 for r in clean if r.unnoticed),
        "verify_catch_rate": _rate(len(caught), len(fired)) if fired else None,
        "verify_catch_ci95": [round(v, 4) for v in wilson(len(caught), len(fired))],
        "books_on_floor": sum(r.on_floor for r in clean),
        "books_disturbed": sum(r.disturbed for r in clean),
        "median_pick_time_s": _round(statistics.median(picks) if picks else None),
        "p95_pick_time_s": _round(percentile(picks, 0.95)),
        "median_clock_pick_s": _round(statistics.median(clock_picks) if clock_picks else None),
        "median_frames": _round(statistics.median(r.frames for r in wins) if wins else None),
        "failure_causes": dict(Counter(r.cause for r in clean if not r.success).most_common()),
        "attempts_histogram": {
            str(k): v for k, v in sorted(Counter(r.attempts for r in wins).items())
        },
        "fault_trials": len(faulty),
        "faults_fired": {k: sum(1 for r in fired if r.fault == k) for k in _kinds(faulty)},
        "faults_caught": {k: sum(1 for r in caught if r.fault == k) for k in _kinds(faulty)},
        "fault_outcomes": dict(
            Counter(f"{r.fault}: {'caught' if r.caught else r.cause}" for r in fired).most_common()
        ),
        "unnoticed_with_faults": sum(1 for r in faulty if r.unnoticed),
        "failed_seeds": [r.seed for r in clean if not r.success],
        "median_wall_s": _round(statistics.median(r.wall_s for r in records) if records else None),
    }


def _kinds(records: Sequence[TrialRecord]) -> list[str]:
    return sorted({r.fault for r in records})


def _rate(k: int, n: int) -> float:
    return round(k / n, 4) if n else 0.0


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, 3)


def render(results: Sequence[Mapping[str, Any]]) -> str:
    """The results as a table, one column per suite and mode, then the failure causes."""
    heads = [f"{r['suite']} {'verify+retry' if r['verify'] else 'no verify'}" for r in results]
    rows: list[tuple[str, list[str]]] = [
        ("world", [str(r["world"]) for r in results]),
        ("clean trials", [str(r["trials"]) for r in results]),
        ("success, 3 attempts", [_pct(r["success_rate"], r["success_ci95"]) for r in results]),
        (
            "first attempt",
            [_pct(r["first_attempt_success_rate"], r["first_attempt_ci95"]) for r in results],
        ),
        ("unnoticed failures", [str(r["unnoticed_failures"]) for r in results]),
        ("verify catch rate", [_catch(r) for r in results]),
        ("books on the floor", [str(r["books_on_floor"]) for r in results]),
        ("books disturbed", [str(r["books_disturbed"]) for r in results]),
        ("median pick (charged)", [_seconds(r["median_pick_time_s"]) for r in results]),
        ("p95 pick (charged)", [_seconds(r["p95_pick_time_s"]) for r in results]),
        ("median pick (clock)", [_seconds(r["median_clock_pick_s"]) for r in results]),
        ("median wall per trial", [_seconds(r["median_wall_s"]) for r in results]),
    ]
    width = max(len(name) for name, _ in rows)
    cols = [max(len(h), *(len(v[i]) for _, v in rows)) for i, h in enumerate(heads)]
    lines = [" " * (width + 2) + "   ".join(h.rjust(c) for h, c in zip(heads, cols, strict=True))]
    for name, values in rows:
        lines.append(
            f"{name:<{width}}  " + "   ".join(v.rjust(c) for v, c in zip(values, cols, strict=True))
        )
    for head, result in zip(heads, results, strict=True):
        if result["failure_causes"]:
            lines.append(f"{head}: failed trials by cause (last skill to fail [world's state])")
            lines += [f"  {count:4d}  {cause}" for cause, count in result["failure_causes"].items()]
        if result["fault_outcomes"]:
            lines.append(f"{head}: injected faults that fired")
            lines += [f"  {count:4d}  {what}" for what, count in result["fault_outcomes"].items()]
    return "\n".join(lines)


def _pct(rate: float, ci: Sequence[float]) -> str:
    return f"{rate:.1%} [{ci[0]:.1%}, {ci[1]:.1%}]"


def _catch(result: Mapping[str, Any]) -> str:
    rate = result["verify_catch_rate"]
    if rate is None:
        return "-"
    fired = sum(result["faults_fired"].values())
    return f"{rate:.1%} of {fired}"


def _seconds(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f} s"
