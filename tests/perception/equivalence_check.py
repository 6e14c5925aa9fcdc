"""Field-by-field comparison of the whole pipeline's output across two versions of the code.

A speed-up that is meant to change no value is checked here on whole frame pairs: the
books (every field of every :class:`BookPose`), the edge lines, the stripe's columns,
rows, prominences, faint flags and contrasts, and the 3-D points, for the three methods
(fit and paper with the laser-off frame, fit without it) on 30 shelves of seed
``[4242, 7, i]`` (every third one nominal, the others with every variation factor) and
the benchmark's all-factors mix of seed 0 (40 shelves): 210 cases. Run the old code with
``save``, the new one with ``check``::

    PYTHONPATH=/path/to/old/tree python tests/perception/equivalence_check.py save out.pkl
    python tests/perception/equivalence_check.py check out.pkl

``check`` prints the cases that differ and in which part, and exits 1 if any does.
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path
from typing import Any

import cv2

from bookbot_bt.config import DATA_DIR
from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.evaluate import varied_frames
from bookbot_bt.perception.locate import analyse
from bookbot_bt.perception.render import FACTORS

PARTS = ("books", "lines", "cols", "rows", "snr", "faint", "contrast", "points")
#: The benchmark's row index of the all-factors mix (nominal, each factor, then "all").
MIX_ROW = 1 + len(FACTORS)


def outputs() -> list[tuple[Any, ...]]:
    """The pipeline's outputs on every case, in a fixed order."""
    cv2.setNumThreads(1)
    sensor = SensorModel.from_yaml(DATA_DIR / "sensor.yaml")
    seeds = [([4242, 7, i], tuple(FACTORS) if i % 3 else ()) for i in range(30)]
    seeds += [([1000, MIX_ROW, i], tuple(FACTORS)) for i in range(40)]
    out = []
    for seed, factors in seeds:
        laser, plain, _, _ = varied_frames(seed, factors, sensor)
        for method, scene in (("fit", plain), ("paper", plain), ("fit", None)):
            r = analyse(laser, sensor, scene, method=method)
            s = r.stripe
            out.append(
                (
                    r.books,
                    r.edge_lines,
                    s.cols.tobytes(),
                    s.rows.tobytes(),
                    s.snr.tobytes(),
                    s.faint.tobytes(),
                    s.contrast.tobytes(),
                    r.points.tobytes(),
                )
            )
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] not in ("save", "check"):
        print("usage: equivalence_check.py save|check FILE", file=sys.stderr)
        return 2
    path = Path(argv[1])
    got = outputs()
    if argv[0] == "save":
        path.write_bytes(pickle.dumps(got))
        print(f"saved {len(got)} cases to {path}")
        return 0
    want = pickle.loads(path.read_bytes())  # a file this script wrote
    bad = 0
    for i, (a, b) in enumerate(zip(want, got, strict=True)):
        parts = [name for name, x, y in zip(PARTS, a, b, strict=True) if x != y]
        if parts:
            bad += 1
            print(f"case {i} differs in {', '.join(parts)}")
    books = sum(len(case[0]) for case in want)
    print(f"{bad} of {len(got)} cases differ ({books} books)")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
