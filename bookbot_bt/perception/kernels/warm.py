"""Compile (or load from the cache) every perception kernel now, rather than on the first
frame: ``python -m bookbot_bt.perception.kernels``. ``make`` runs it once after installing
(numba's first compile of the kernels takes about 10-15 s of CPU; loading them from the
cache later takes a fraction of a second), so no run and no test pays for it."""

from __future__ import annotations

import time


def warm() -> float:
    """Run the pipeline once on a rendered shelf, with and without the laser-off frame
    (every kernel, with the argument types the pipeline gives it); the seconds it took."""
    import cv2

    from bookbot_bt.config import DATA_DIR
    from bookbot_bt.perception import SensorModel, locate_books
    from bookbot_bt.perception.evaluate import varied_frames

    start = time.perf_counter()
    cv2.setNumThreads(1)
    sensor = SensorModel.from_yaml(DATA_DIR / "sensor.yaml")
    laser, plain, _, _ = varied_frames([0, 0, 0], (), sensor)
    locate_books(laser, sensor, plain)
    locate_books(laser, sensor)
    return time.perf_counter() - start


def main() -> int:
    print(f"perception kernels ready ({warm():.1f} s)")
    return 0
