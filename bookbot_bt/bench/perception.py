"""`bookbot bench perception`: accuracy and speed of `locate_books` on randomised shelves.

One row per variation factor (`bookbot_bt.perception.render.FACTORS`: spine profiles,
seams, gaps, leans, fill, the board's ends, sizes, appearance, titles, exposure, stripe,
ghosts, blur, lighting, noise, calibration error), each on ``--scenes`` shelves with that
factor alone on, plus the nominal shelf (no factor) and the all-factors mix on
``--mix-scenes`` shelves. Every row scores the default method against the renderer's
ground truth: recall, precision, boundary, thickness and lean errors (median, 95th
percentile), and the strict figures (one-to-one matches, merged and split books counted
as failures: `perception.evaluate`). On the mix, the paper's method and the laser frame
alone are scored too, and all three are timed per frame pair against the bare image passes
they cannot avoid (undistorting both frames and one Sobel pass), in the same run, on one
core (CPU time, OpenCV on one thread). Books whose stripe the frames do not show (black
spines, burnt out white ones) are counted apart (``unlit``) and left out of recall. The shelves are
drawn from ``np.random.default_rng([1000 + seed, row, i])``: seeds the tests never use.
It also measures the stripe-centre estimators on flat boards at known distances.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any

BENCH_SEED_BASE = 1000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--scenes", type=int, default=10, help="shelves per factor's row (default 10)"
    )
    parser.add_argument(
        "--mix-scenes", type=int, default=40, help="shelves of the all-factors mix (default 40)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the shelves (default 0)")
    parser.add_argument("--sensor", default=None, help="sensor file (default: the shipped one)")
    parser.add_argument(
        "--rows", default=None, help="comma-separated rows to run (default: every factor)"
    )
    parser.add_argument(
        "--no-stripe-study", action="store_true", help="skip the stripe estimators' study"
    )


def _best_time(fn: Any, repeats: int = 3) -> float:
    """The least CPU time (s) of a few runs: OpenCV runs on one thread, so this is one
    core's work, unaffected by other processes sharing the machine."""
    best = math.inf
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best


def _stripe_study(sensor: Any, seed: int) -> dict[str, Any]:
    import numpy as np

    from bookbot_bt.perception.render import RenderOptions, render_flat_board
    from bookbot_bt.perception.render.boards import facing_board
    from bookbot_bt.perception.stripe import ESTIMATORS, extract_stripe

    rng = np.random.default_rng(seed)
    boards = [
        facing_board(d, yaw=math.radians(yaw), pitch=math.radians(pitch))
        for d in (0.2, 0.25, 0.3)
        for yaw, pitch in ((0, 0), (12, 0), (-8, 5))
    ]
    frames = []
    for T in boards:
        gain = float(rng.uniform(300, 900))  # from unsaturated to strongly saturated
        laser, plain = render_flat_board(sensor, T, rng, options=RenderOptions(laser_gain=gain))
        frames.append((T, laser, plain))
    out: dict[str, Any] = {}
    for space in ("distorted", "undistorted"):
        for name in ESTIMATORS:
            errors = []
            elapsed = []
            for T, laser, plain in frames:
                n = T[:3, 2]
                offset = float(n @ T[:3, 3])

                def measure(
                    laser: Any = laser, plain: Any = plain, space: str = space, name: str = name
                ) -> Any:
                    if space == "undistorted":
                        rl, rp = sensor.undistort(laser), sensor.undistort(plain)
                        s = extract_stripe(rl, sensor.threshold, rp, estimator=name)
                        return np.column_stack([s.cols, s.rows])
                    s = extract_stripe(laser, sensor.threshold, plain, estimator=name)
                    return sensor.undistort_pixels(np.column_stack([s.cols, s.rows]))

                elapsed.append(_best_time(measure))
                pix = measure()
                pts = sensor.triangulate(pix)
                rays = sensor.rays(pix)
                truth = rays * (offset / (rays @ n))[:, None]
                inner = (pix[:, 0] > 8) & (pix[:, 0] < sensor.width - 9)
                errors.extend(np.linalg.norm(pts - truth, axis=1)[inner].tolist())
            out[f"{space}/{name}"] = {
                "depth_median_mm": float(np.median(errors) * 1e3),
                "depth_p95_mm": float(np.percentile(errors, 95) * 1e3),
                "ms": float(np.median(elapsed) * 1e3),
            }
    return out


METHODS = (("fit", "fit", True), ("paper", "paper", True), ("laser_only", "fit", False))
MEASURES = (
    ("recall", "{:.1%}", ">= 99%"),
    ("precision", "{:.1%}", ">= 99%"),
    ("boundary_median_mm", "{:.2f}", "<= 0.4"),
    ("boundary_p95_mm", "{:.2f}", "<= 1.5"),
    ("thickness_median_mm", "{:.2f}", "<= 0.8"),
    ("thickness_p95_mm", "{:.2f}", "<= 2.5"),
    ("lean_median_deg", "{:.2f}", "<= 0.5"),
    ("lean_p95_deg", "{:.2f}", "<= 2"),
)

#: The strict figures (perception.evaluate): merged and split books counted as failures.
STRICT = (
    ("strict_recall", "{:.1%}", ""),
    ("strict_precision", "{:.1%}", ""),
    ("merged", "{:.0f}", ""),
    ("split", "{:.0f}", ""),
)


def _rows(args: argparse.Namespace) -> list[tuple[int, str, tuple[str, ...]]]:
    """The rows to run: (index in the full list, which seeds its shelves; name; factors).
    ``--rows`` picks some; each keeps its index, so it draws the same shelves as in a
    full run."""
    from bookbot_bt.perception.render import FACTORS

    rows = [("nominal", ()), *((name, (name,)) for name in FACTORS), ("all", tuple(FACTORS))]
    indexed = [(r, name, factors) for r, (name, factors) in enumerate(rows)]
    if args.rows:
        wanted = [r.strip() for r in args.rows.split(",") if r.strip()]
        unknown = sorted(set(wanted) - {name for name, _ in rows})
        if unknown:
            raise SystemExit(f"bookbot bench perception: unknown row(s) {unknown}")
        indexed = [row for row in indexed if row[1] in wanted]
    return indexed


def run(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import SensorModel, locate_books
    from bookbot_bt.perception.evaluate import Score, varied_frames

    cv2.setNumThreads(1)
    sensor = SensorModel.from_yaml(args.sensor or DATA_DIR / "sensor.yaml")
    report: dict[str, Any] = {"seed": args.seed, "rows": {}}
    times: dict[str, list[float]] = {"bare": [], **{m: [] for m, _, _ in METHODS}}
    for r, name, factors in _rows(args):
        mix = name == "all"
        count = max(args.mix_scenes if mix else args.scenes, 1)
        scores = {m: Score() for m, _, _ in METHODS} if mix else {"fit": Score()}
        for i in range(count):
            laser, plain, truths, lit = varied_frames(
                [BENCH_SEED_BASE + args.seed, r, i], factors, sensor
            )
            for key, method, with_plain in METHODS:
                if key not in scores:
                    continue
                other = plain if with_plain else None
                scores[key].add(locate_books(laser, sensor, other, method=method), truths, lit)
                if mix:
                    times[key].append(
                        _best_time(
                            lambda m=method, a=laser, b=other: locate_books(a, sensor, b, method=m)
                        )
                    )
            if mix:

                def bare(laser: Any = laser, plain: Any = plain) -> None:
                    rect = sensor.undistort(plain)
                    sensor.undistort(laser)
                    cv2.Sobel(rect, cv2.CV_32F, 1, 0, ksize=3)

                times["bare"].append(_best_time(bare))
        report["rows"][name] = {
            "factors": list(factors),
            "scenes": count,
            **{key: score.summary() for key, score in scores.items()},
        }
    if times["bare"]:
        bare_ms = float(np.median(times["bare"]) * 1e3)
        report["bare_passes_ms"] = bare_ms
        for key, _, _ in METHODS:
            ms = float(np.median(times[key]) * 1e3)
            report["rows"]["all"][key].update(
                {"ms_per_frame_pair": ms, "ratio_to_bare": ms / bare_ms}
            )
    if not args.no_stripe_study:
        report["stripe_estimators"] = _stripe_study(sensor, args.seed)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    _print(report)
    return 0


def _print(report: dict[str, Any]) -> None:
    labels = ["recall", "prec.", "bnd med", "bnd p95", "thk med", "thk p95", "lean med", "p95"]
    labels += ["strict R", "strict P", "merged", "split"]
    print(f"perception on randomised shelves (seed {report['seed']}), method fit (default)")
    print(
        f"  {'row':12} {'shelves':>7} {'books':>6} {'unlit':>5} "
        + " ".join(f"{x:>8}" for x in labels)
    )
    for name, row in report["rows"].items():
        fit = row["fit"]
        values = " ".join(f"{fmt.format(fit[key]):>8}" for key, fmt, _ in (*MEASURES, *STRICT))
        print(f"  {name:12} {row['scenes']:>7} {fit['books']:>6.0f} {fit['unlit']:>5.0f} {values}")
    print("  (mm and deg; unlit: books whose stripe the frames do not show, left out of recall;")
    print("   strict: one-to-one matches by the spans' overlap, so merged and split books count)")
    print("  targets: " + ", ".join(f"{key} {target}" for key, _, target in MEASURES))
    mix = report["rows"].get("all")
    if mix and "paper" in mix:
        print(
            f"  the all-factors mix, three methods (bare passes {report['bare_passes_ms']:.2f} ms):"
        )
        print(f"    {'measure':22} {'fit':>10} {'paper':>10} {'laser only':>11}")
        for key, fmt, _ in (
            *MEASURES,
            *STRICT,
            ("ms_per_frame_pair", "{:.2f}", ""),
            ("ratio_to_bare", "{:.2f}", ""),
        ):
            cells = [fmt.format(mix[m][key]) for m, _, _ in METHODS]
            print(f"    {key:22} {cells[0]:>10} {cells[1]:>10} {cells[2]:>11}")
        print("    (fit and paper use the laser-off frame; laser only: method fit without it)")
    if "stripe_estimators" in report:
        print("  stripe estimators on flat boards: depth error median / p95 (mm), ms")
        for name, figures in report["stripe_estimators"].items():
            print(
                f"    {name:22} {figures['depth_median_mm']:.3f} / {figures['depth_p95_mm']:.3f}"
                f"   {figures['ms']:.2f} ms"
            )
