"""`bookbot bench perception`: accuracy and speed of `locate_books` on rendered shelves.

For ``--scenes`` seeded random shelves (books A5 to A4, 12 to 50 mm thick, gaps of 0 to
40 mm, leaning up to 25 degrees, rounded edges, titles, a ghost reflection in a third of
the frames), seen from wavering scan poses, it scores both methods ("fit", the default,
and "paper", with the laser-off frame; and "fit" on the laser frame alone) against the
renderer's ground truth: recall, precision, boundary, lean and
thickness errors (median, 95th percentile). It times `locate_books` per frame pair and
the bare image passes it cannot avoid (undistorting both frames and one Sobel pass) in the
same run, on one core (CPU time, OpenCV on one thread). It also measures the
stripe-centre estimators on flat boards at known distances, on the distorted frame
(points undistorted) and on undistorted frames.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenes", type=int, default=40, help="rendered shelves (default 40)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the shelves (default 0)")
    parser.add_argument("--sensor", default=None, help="sensor file (default: the shipped one)")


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


def run(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import SensorModel, locate_books
    from bookbot_bt.perception.evaluate import Score, bench_scene
    from bookbot_bt.perception.render import ground_truth, render_pair

    cv2.setNumThreads(1)
    sensor = SensorModel.from_yaml(args.sensor or DATA_DIR / "sensor.yaml")
    scores = {"fit": Score(), "paper": Score(), "laser_only": Score()}
    times: dict[str, list[float]] = {m: [] for m in (*scores, "bare", "render")}
    for i in range(max(args.scenes, 1)):
        scene, T, options, rng = bench_scene(args.seed, i, sensor.width)
        start = time.process_time()
        laser, plain = render_pair(scene, T, sensor, rng, options)
        times["render"].append(time.process_time() - start)
        truths = ground_truth(scene, T, sensor)

        def bare(laser: Any = laser, plain: Any = plain) -> None:
            rect = sensor.undistort(plain)
            sensor.undistort(laser)
            cv2.Sobel(rect, cv2.CV_32F, 1, 0, ksize=3)

        times["bare"].append(_best_time(bare))
        for key, score in scores.items():
            method = "fit" if key == "laser_only" else key
            scene_image = None if key == "laser_only" else plain
            score.add(locate_books(laser, sensor, scene_image, method=method), truths)
            times[key].append(
                _best_time(
                    lambda m=method, a=laser, b=scene_image: locate_books(a, sensor, b, method=m)
                )
            )
    bare_ms = float(np.median(times["bare"]) * 1e3)
    report: dict[str, Any] = {
        "scenes": args.scenes,
        "seed": args.seed,
        "bare_passes_ms": bare_ms,
        "render_pair_ms": float(np.median(times["render"]) * 1e3),
    }
    for method, score in scores.items():
        ms = float(np.median(times[method]) * 1e3)
        report[method] = {**score.summary(), "ms_per_frame_pair": ms, "ratio_to_bare": ms / bare_ms}
    report["stripe_estimators"] = _stripe_study(sensor, args.seed)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"perception on {args.scenes} rendered shelves (seed {args.seed}), one core")
    print(f"  bare passes (undistort both frames + Sobel): {bare_ms:.2f} ms")
    print(f"  render_pair: {report['render_pair_ms']:.1f} ms per frame pair")
    rows = [
        ("books fully in view", "books", "{:.0f}", None),
        ("recall", "recall", "{:.1%}", ">= 98%"),
        ("precision", "precision", "{:.1%}", ">= 98%"),
        ("boundary error median (mm)", "boundary_median_mm", "{:.2f}", "<= 0.5"),
        ("boundary error p95 (mm)", "boundary_p95_mm", "{:.2f}", "<= 1.5"),
        ("lean error median (deg)", "lean_median_deg", "{:.2f}", "<= 0.5"),
        ("lean error p95 (deg)", "lean_p95_deg", "{:.2f}", "<= 2"),
        ("thickness error median (mm)", "thickness_median_mm", "{:.2f}", "<= 1"),
        ("thickness error p95 (mm)", "thickness_p95_mm", "{:.2f}", None),
        ("ms per frame pair", "ms_per_frame_pair", "{:.2f}", None),
        ("ratio to the bare passes", "ratio_to_bare", "{:.2f}", "<= 4"),
    ]
    print(f"  {'measure':30} {'fit':>10} {'paper':>10} {'laser only':>11}   target")
    for label, key, fmt, target in rows:
        values = [fmt.format(report[m][key]) for m in scores]
        print(f"  {label:30} {values[0]:>10} {values[1]:>10} {values[2]:>11}   {target or ''}")
    print("  (fit and paper use the laser-off frame; laser only: method fit without it)")
    print("  stripe estimators on flat boards: depth error median / p95 (mm), ms")
    for name, figures in report["stripe_estimators"].items():
        print(
            f"    {name:22} {figures['depth_median_mm']:.3f} / {figures['depth_p95_mm']:.3f}"
            f"   {figures['ms']:.2f} ms"
        )
    return 0
