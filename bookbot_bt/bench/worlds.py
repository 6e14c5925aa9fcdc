"""`bookbot bench fetch_book --world both`: the two worlds on the same trials, side by side.

Every trial (suite, seed, mode, fault) runs once on the geometric world and once on the
physics world (MuJoCo, `bookbot_bt.drivers.sim.physics`), each built from the same seed:
the same books, the same catalogue entry, the same base noise and wavering. The report
gives each world's figures (`bookbot_bt.bench.report`), the disagreement table (the trials
whose outcome differs, with the cause each world gave), and the physics world's speed:
simulated seconds per wall second and the wall and CPU time of a whole fetch, world
building included, against the geometric world's in the same run.
"""

from __future__ import annotations

import statistics
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from bookbot_bt.bench.report import render, summarise, wilson
from bookbot_bt.bench.suite import Suite
from bookbot_bt.bench.trial import TrialRecord, run_trial

#: The worlds compared, in the report's order.
WORLDS = ("geometric", "physics")


@dataclass(frozen=True)
class Timed:
    """A trial's record and its whole wall and CPU time (world building included); the CPU
    time is the trial's process alone, so it does not grow with the machine's load."""

    record: TrialRecord
    total_wall_s: float
    total_cpu_s: float = 0.0


@dataclass(frozen=True)
class Disagreement:
    """One trial whose two worlds ended differently."""

    suite: str
    verify: bool
    seed: int
    fault: str
    target: str
    geometric: str  # "success" or the geometric world's cause
    physics: str

    @property
    def kind(self) -> str:
        """Which world succeeded: "geometric only", "physics only" or "both failed"."""
        if self.geometric == "success":
            return "geometric only"
        if self.physics == "success":
            return "physics only"
        return "both failed"


def timed_trial(item: tuple[Suite, int, bool, str, str]) -> Timed:
    """One trial on one world, timed as a whole (picklable for a process pool)."""
    suite, seed, verify, fault, world = item
    start, cpu = time.perf_counter(), time.process_time()
    record = run_trial(suite, seed, verify=verify, fault=fault, world=world)
    return Timed(record, time.perf_counter() - start, time.process_time() - cpu)


def work_both(
    suites: Sequence[Suite], trials: int, seed: int, modes: Sequence[bool]
) -> list[tuple[Suite, int, bool, str, str]]:
    """The trials to run on both worlds: the clean seeds and the fault trials of each suite
    and mode, as `bookbot bench fetch_book` runs them on one world (both worlds inject
    the faults, so verification's catch rate is measured in each)."""
    from bookbot_bt.bench.fetch_book import work_of

    return [
        (suite, trial_seed, verify, fault, world)
        for (suite, trial_seed, verify, fault, _) in work_of(suites, trials, seed, modes, None)
        for world in WORLDS
    ]


def _outcome(record: TrialRecord) -> str:
    return "success" if record.success else record.cause or record.reason or "failed"


def disagreements(records: Sequence[TrialRecord]) -> list[Disagreement]:
    """The trials run on both worlds whose outcomes (success, or the cause) differ."""
    by_key: dict[tuple[str, bool, int, str], dict[str, TrialRecord]] = {}
    for r in records:
        by_key.setdefault((r.suite, r.verify, r.seed, r.fault), {})[r.world] = r
    out = []
    for (suite, verify, seed, fault), pair in sorted(by_key.items()):
        if set(pair) != set(WORLDS):
            continue
        geometric, physics = _outcome(pair["geometric"]), _outcome(pair["physics"])
        if geometric != physics:
            target = pair["geometric"].target
            out.append(Disagreement(suite, verify, seed, fault, target, geometric, physics))
    return out


def speed(timed: Sequence[Timed]) -> dict[str, Any]:
    """Per world: median simulated seconds per wall second (the tree's run) and the median
    and largest wall time of a whole trial, world building included."""
    out: dict[str, Any] = {}
    for world in WORLDS:
        mine = [t for t in timed if t.record.world == world]
        if not mine:
            continue
        rates = [t.record.clock_s / t.record.wall_s for t in mine if t.record.wall_s > 0]
        walls = [t.total_wall_s for t in mine]
        cpus = [t.total_cpu_s for t in mine]
        out[world] = {
            "trials": len(mine),
            "median_sim_s_per_wall_s": round(statistics.median(rates), 2) if rates else None,
            "median_trial_wall_s": round(statistics.median(walls), 2),
            "max_trial_wall_s": round(max(walls), 2),
            "median_trial_cpu_s": round(statistics.median(cpus), 2),
            "max_trial_cpu_s": round(max(cpus), 2),
            "median_clock_s": round(statistics.median(t.record.clock_s for t in mine), 2),
        }
    if set(out) == set(WORLDS):
        out["physics_over_geometric_wall"] = round(
            out["physics"]["median_trial_wall_s"] / out["geometric"]["median_trial_wall_s"], 2
        )
    return out


def compare(
    timed: Sequence[Timed], suites: Sequence[Suite], modes: Sequence[bool]
) -> dict[str, Any]:
    """Both worlds' figures per suite and mode, the disagreements and the speed."""
    records = [t.record for t in timed]
    results = []
    for suite in suites:
        for verify in modes:
            for world in WORLDS:
                group = [
                    r
                    for r in records
                    if r.suite == suite.name and r.verify == verify and r.world == world
                ]
                if group:
                    results.append(summarise(group))
    found = disagreements(records)
    pairs = len(records) // len(WORLDS)
    same = pairs - len(found)
    low, high = wilson(same, pairs)
    return {
        "results": results,
        "pairs": pairs,
        "agreement_rate": round(same / pairs, 4) if pairs else 0.0,
        "agreement_ci95": [round(low, 4), round(high, 4)],
        "disagreements": [{**d.__dict__, "kind": d.kind} for d in found],
        "disagreement_kinds": dict(Counter(d.kind for d in found).most_common()),
        "speed": speed(timed),
    }


def render_comparison(figures: Mapping[str, Any]) -> str:
    """The figures side by side, then the disagreement table and the speed."""
    lines = [render(figures["results"]), ""]
    pairs, rate, ci = figures["pairs"], figures["agreement_rate"], figures["agreement_ci95"]
    lines.append(
        f"the worlds agree on {rate:.1%} [{ci[0]:.1%}, {ci[1]:.1%}] of {pairs} trials"
        f" ({', '.join(f'{n} {k}' for k, n in figures['disagreement_kinds'].items()) or 'all'})"
    )
    if figures["disagreements"]:
        lines.append("trials where the outcomes differ:")
        head = ("suite", "mode", "seed", "target", "geometric", "physics")
        rows = [
            (
                d["suite"],
                ("verify" if d["verify"] else "once") + (f" {d['fault']}" if d["fault"] else ""),
                str(d["seed"]),
                d["target"],
                d["geometric"],
                d["physics"],
            )
            for d in figures["disagreements"]
        ]
        widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        widths[-2] = min(widths[-2], 60)
        for row in (head, *rows):
            cells = [c[:60].ljust(w) for c, w in zip(row, widths, strict=True)]
            lines.append("  " + "  ".join(cells).rstrip())
    lines.append("speed (median over the trials; a trial's wall includes building the world):")
    for world, s in figures["speed"].items():
        if world in WORLDS:
            lines.append(
                f"  {world:<9}  {s['median_sim_s_per_wall_s']} sim s per wall s,"
                f" trial wall {s['median_trial_wall_s']:.1f} s median,"
                f" {s['max_trial_wall_s']:.1f} s max; CPU {s['median_trial_cpu_s']:.1f} s median,"
                f" {s['max_trial_cpu_s']:.1f} s max; clock {s['median_clock_s']:.1f} s"
            )
    ratio = figures["speed"].get("physics_over_geometric_wall")
    if ratio is not None:
        lines.append(f"  physics / geometric wall per trial: {ratio}")
    return "\n".join(lines)


def run_both(
    suites: Sequence[Suite], trials: int, seed: int, modes: Sequence[bool], jobs: int
) -> dict[str, Any]:
    """Run every trial on both worlds (in parallel processes when ``jobs`` > 1)."""
    work = work_both(suites, trials, seed, modes)
    if jobs > 1 and len(work) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=min(jobs, len(work))) as pool:
            timed = list(pool.map(timed_trial, work, chunksize=1))
    else:
        timed = [timed_trial(item) for item in work]
    return compare(timed, suites, modes)
