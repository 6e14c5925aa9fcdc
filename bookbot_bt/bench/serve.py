"""`bookbot bench serve`: the web service's two figures, measured on 127.0.0.1.

1. **Request to delivered** on the simulation: catalogue books away from the boards' ends,
   chosen from the seed, are requested one after another through the service (the same
   store, dispatcher and robot worker as `bookbot serve`, in this process); for each, the
   robot's clock and the wall clock from the request's creation to ``delivered``. With
   ``--fast`` (the default here) the simulated clock runs as fast as it goes; with
   ``--realtime`` it is paced to the wall clock, as a reader would wait.
2. **API latency under concurrent readers**: a `bookbot serve --fast` process is started on
   a free port of 127.0.0.1 with the robot kept busy; first one reader, then ``--readers``
   readers at once (each its own session) poll as the page does: the queue and the
   robot's state every ``--interval`` seconds, a catalogue search every fifth poll, for
   ``--seconds``. Latency is the wall time of each call seen by the client (the load runs
   in this process, so its own scheduling is included); the one-reader run is the
   baseline of the same machine at the same time.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bookbot_bt.bench.report import percentile, wilson

#: Targets are chosen this far inside the board's ends, so a view holds them whole.
END_MARGIN_M = 0.12

#: Words the simulated readers search for.
WORDS = ("lantern", "river", "history", "garden", "atlas", "optics", "winter", "qa", "rossi")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--requests", type=int, default=10, help="books to deliver (10)")
    parser.add_argument("--seed", type=int, default=0, help="the simulation's seed (0)")
    parser.add_argument(
        "--realtime", action="store_true", help="pace the simulated clock to the wall clock"
    )
    parser.add_argument("--readers", type=int, default=50, help="concurrent readers (50)")
    parser.add_argument("--seconds", type=float, default=20.0, help="length of each load (20 s)")
    parser.add_argument("--interval", type=float, default=1.0, help="poll interval (1 s)")
    parser.add_argument(
        "--skip", choices=("delivery", "load"), help="leave out one of the two measurements"
    )
    parser.add_argument(
        "--in-process",
        action="store_true",
        help="load a server whose robot worker runs in its own process's thread",
    )


def run(args: argparse.Namespace) -> int:
    if args.requests < 1 or args.readers < 1 or args.seconds <= 0 or args.interval <= 0:
        print(
            "bookbot bench serve: --requests and --readers must be at least 1, --seconds and"
            " --interval positive",
            file=sys.stderr,
        )
        return 2
    import logging

    logging.getLogger("bookbot").setLevel(logging.ERROR)
    figures: dict[str, Any] = {}
    if args.skip != "delivery":
        figures["delivery"] = deliveries(args.requests, args.seed, fast=not args.realtime)
    if args.skip != "load":
        figures["load"] = asyncio.run(
            load(args.readers, args.seconds, args.interval, args.seed, args.in_process)
        )
    print(json.dumps(figures, indent=2) if args.json else render(figures))
    return 0


# --- request to delivered --------------------------------------------------------------
def targets(entries: list[Any], library: Any, count: int, seed: int) -> list[Any]:
    """``count`` catalogue entries away from the boards' ends, chosen from ``seed``."""
    inside = [
        e
        for e in entries
        if abs(e.position_m) <= library.shelf(e.shelf).length_m / 2 - END_MARGIN_M
    ]
    rng = random.Random(seed)
    return rng.sample(inside, min(count, len(inside)))


def deliveries(count: int, seed: int, *, fast: bool) -> dict[str, Any]:
    """Request ``count`` books one after another; their times to ``delivered``."""
    from bookbot_bt.serve.setup import open_service

    with tempfile.TemporaryDirectory(prefix="bookbot-bench-serve-") as folder:
        service, _, _ = open_service(db=Path(folder) / "serve.db", fast=fast, seed=seed)
        try:
            entries = service.store.search("", limit=10**6, offset=0)[1]
            chosen = targets(entries, service.library, count, seed)
            rows = [_deliver(service, entry.id) for entry in chosen]
        finally:
            service.stop()
            service.store.close()
    done = [row for row in rows if row["state"] == "delivered"]
    low, high = wilson(len(done), len(rows))
    return {
        "mode": "fast" if fast else "realtime",
        "requests": len(rows),
        "delivered": len(done),
        "delivered_rate": round(len(done) / len(rows), 3) if rows else None,
        "delivered_rate_ci95": [round(low, 3), round(high, 3)],
        "clock_s_median": _median([row["clock_s"] for row in done]),
        "wall_s_median": _median([row["wall_s"] for row in done]),
        "clock_s_range": _range([row["clock_s"] for row in done]),
        "wall_s_range": _range([row["wall_s"] for row in done]),
        "failures": [f"{row['book']}: {row['reason']}" for row in rows if row not in done],
        "per_request": rows,
    }


def _deliver(service: Any, book_id: str) -> dict[str, Any]:
    service.wait_for(lambda: service.link.state().mode == "idle", 300.0)
    start_wall = time.monotonic()
    request = service.request_book("bench", book_id)
    service.wait_for(lambda: not service.store.request(request.id).open, 1800.0)
    wall_s = time.monotonic() - start_wall
    ended = service.store.request(request.id)
    end_clock = ended.duration_clock_s or 0.0
    return {
        "book": book_id,
        "state": ended.state,
        "reason": ended.reason,
        "attempts": ended.attempts,
        "clock_s": round(end_clock, 2),
        "wall_s": round(wall_s, 2),
    }


# --- latency under load ----------------------------------------------------------------
async def load(
    readers: int, seconds: float, interval_s: float, seed: int, in_process: bool = False
) -> dict[str, Any]:
    """One reader, then ``readers`` readers, polling a fresh `bookbot serve` for ``seconds``
    each (the baseline and the load, on the same server with its robot at work)."""
    import httpx

    with tempfile.TemporaryDirectory(prefix="bookbot-bench-serve-") as folder:
        command = [
            sys.executable, "-m", "bookbot_bt.cli", "serve", "--port", "0",
            "--db", str(Path(folder) / "serve.db"), "--seed", str(seed),
        ]  # fmt: skip
        if in_process:
            command.append("--in-process")
        process = subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True
        )
        try:
            assert process.stdout is not None
            url = process.stdout.readline().split()[2].rstrip("/")
            limits = httpx.Limits(max_connections=readers * 2 + 8)
            async with httpx.AsyncClient(base_url=url, timeout=30, limits=limits) as warm:
                await _keep_busy(warm)
            runs: dict[str, Any] = {}
            for name, count in (("baseline", 1), ("loaded", readers)):
                stop_at = time.monotonic() + seconds
                results = await asyncio.gather(
                    *(_reader(url, i, stop_at, interval_s, seed) for i in range(count))
                )
                runs[name] = _figures(results, count, seconds, interval_s)
        finally:
            process.terminate()
            process.wait(30)
            if process.stdout is not None:
                process.stdout.close()
    runs["robot_worker"] = "in-process thread" if in_process else "own process"
    return runs


def _figures(
    results: list[tuple[list[float], int]], readers: int, seconds: float, interval_s: float
) -> dict[str, Any]:
    latencies = [ms for result in results for ms in result[0]]
    errors = sum(result[1] for result in results)
    return {
        "readers": readers,
        "seconds": seconds,
        "interval_s": interval_s,
        "calls": len(latencies) + errors,
        "errors": errors,
        "calls_per_s": round((len(latencies) + errors) / seconds, 1),
        "latency_ms": {
            "p50": _round(percentile(latencies, 0.50)),
            "p95": _round(percentile(latencies, 0.95)),
            "p99": _round(percentile(latencies, 0.99)),
            "max": _round(max(latencies) if latencies else None),
        },
    }


async def _keep_busy(client: Any) -> None:
    """Three readers ask for three books each, so that the robot works during the load."""
    books = (await client.get("/api/catalogue", params={"q": "", "limit": 100})).json()["items"]
    for i in range(3):
        client.cookies.clear()
        csrf = (await client.post("/api/session")).json()["csrf"]
        for book in books[10 + 3 * i : 13 + 3 * i]:
            await client.post(
                "/api/requests", json={"book_id": book["id"]}, headers={"X-CSRF-Token": csrf}
            )


async def _reader(
    url: str, index: int, stop_at: float, interval_s: float, seed: int
) -> tuple[list[float], int]:
    import httpx

    rng = random.Random(seed * 1000 + index)
    latencies: list[float] = []
    errors = 0
    async with httpx.AsyncClient(base_url=url, timeout=30) as client:

        async def call(path: str, **params: Any) -> None:
            nonlocal errors
            start = time.perf_counter()
            try:
                answer = await client.get(path, params=params or None)
                ok = answer.status_code == 200
            except httpx.HTTPError:
                ok = False
            if ok:
                latencies.append((time.perf_counter() - start) * 1e3)
            else:
                errors += 1

        await client.post("/api/session")
        await asyncio.sleep(rng.uniform(0, interval_s))  # readers do not poll in step
        polls = 0
        while time.monotonic() < stop_at:
            started = time.monotonic()
            await call("/api/requests")
            await call("/api/robot")
            if polls % 5 == 0:
                await call("/api/catalogue", q=rng.choice(WORDS), limit=20)
            polls += 1
            await asyncio.sleep(max(0.0, interval_s - (time.monotonic() - started)))
    return latencies, errors


# --- figures ---------------------------------------------------------------------------
def _median(values: list[float]) -> float | None:
    return round(statistics.median(values), 2) if values else None


def _range(values: list[float]) -> list[float] | None:
    return [round(min(values), 2), round(max(values), 2)] if values else None


def _round(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else round(value, 1)


def render(figures: dict[str, Any]) -> str:
    """The figures as a short table."""
    lines = []
    delivery = figures.get("delivery")
    if delivery:
        low, high = delivery["delivered_rate_ci95"]
        lines += [
            f"request -> delivered ({delivery['mode']} clock, {delivery['requests']} requests)",
            f"  delivered        {delivery['delivered']}/{delivery['requests']}"
            f"  (95% CI {low:.0%} to {high:.0%})",
            f"  clock, median    {delivery['clock_s_median']} s  range {delivery['clock_s_range']}",
            f"  wall, median     {delivery['wall_s_median']} s  range {delivery['wall_s_range']}",
        ]
        lines += [f"  failed: {failure}" for failure in delivery["failures"]]
    load_figures = figures.get("load")
    if load_figures:
        lines.append(
            f"API latency, readers polling on 127.0.0.1 (ms; robot worker:"
            f" {load_figures['robot_worker']})"
        )
        lines.append("  readers  calls/s  errors    p50    p95    p99    max")
        for key in ("baseline", "loaded"):
            f = load_figures[key]
            ms = f["latency_ms"]
            lines.append(
                f"  {f['readers']:>7}  {f['calls_per_s']:>7}  {f['errors']:>6}"
                f"  {ms['p50']:>5}  {ms['p95']:>5}  {ms['p99']:>5}  {ms['max']:>5}"
            )
        base, loaded = load_figures["baseline"]["latency_ms"], load_figures["loaded"]["latency_ms"]
        if base["p50"] and loaded["p50"]:
            lines.append(
                f"  loaded / baseline: p50 x{loaded['p50'] / base['p50']:.1f},"
                f" p95 x{loaded['p95'] / base['p95']:.1f}"
            )
    return "\n".join(lines)
