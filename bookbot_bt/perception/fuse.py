"""Boundaries from both sensors (method "fit"): the stripe's faces split where the
laser-off frame shows a seam, grooves resolved at their bottom, every end labelled.

A face's end is one of ``KINDS``:

- ``"gap"``: the stripe ends at an empty space or a depth step; the edge is the stripe's
  end moved out by the edge's estimated rounding (:mod:`rounding`);
- ``"groove"``: two touching rounded edges dent the stripe; both books' edges lie at the
  groove's bottom (the vertex of a parabola through its three deepest points);
- ``"seam"``: a straight spine-long line of the laser-off frame splits a face
  (:mod:`seams`); both edges lie on it;
- ``"border"``: the stripe or the edge reaches the image border (the book is partial).

Each end carries a confidence in [0, 1] (``BookPose.confidence_left`` / ``_right``): for
gaps, the share of the edge's image rows that support a straight edge line (a real spine
edge has 65 to 72 of 72) times the stripe's clearness at that end; for grooves, how far
the dent stands out of the depth noise; for seams, the image and stripe evidence
(``Seam.confidence``). It orders boundaries by evidence; it is not a calibrated
probability.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face, fit_face
from bookbot_bt.perception.order_stats import clamp, median
from bookbot_bt.perception.seams import Seam

FloatArray = NDArray[np.float64]
KINDS = ("gap", "groove", "seam", "border")
#: The widest groove: the two faces' facing ends at most this far apart (touching edges
#: of up to 6 mm radius leave about 2 mm between the stripe's last points), m.
GROOVE_SPAN_M = 0.004


@dataclass(frozen=True)
class Ends:
    """Per face: fixed edge positions (NaN where free), kinds and confidences."""

    fixed_left: FloatArray
    fixed_right: FloatArray
    kind_left: tuple[str, ...]
    kind_right: tuple[str, ...]
    confidence_left: FloatArray
    confidence_right: FloatArray


def _groove_bottom(points: FloatArray, k: int) -> tuple[float, float]:
    """y of a groove's bottom at point k (sub-sample) and its depth below its sides (m)."""
    y, x = points[k - 1 : k + 2, 1], points[k - 1 : k + 2, 0]
    A = np.column_stack([y * y, y, np.ones(3)])
    try:
        a, b, _ = np.linalg.solve(A, x)
    except np.linalg.LinAlgError:
        return float(y[1]), 0.0
    vertex = -b / (2 * a) if a < 0 else y[1]
    vertex = float(clamp(vertex, y[2], y[0]))
    return vertex, float(x[1] - max(x[0], x[2]))


def resolve(points: FloatArray, faces: list[Face], seams: list[Seam]) -> tuple[list[Face], Ends]:
    """Split the faces at the seams; fix the ends at grooves and seams."""
    out: list[Face] = []
    fl: list[float] = []
    fr: list[float] = []
    kl: list[str] = []
    kr: list[str] = []
    cl: list[float] = []
    cr: list[float] = []
    by_face: dict[int, list[Seam]] = {}
    for seam in seams:
        by_face.setdefault(seam.face, []).append(seam)
    for i, face in enumerate(faces):
        start = face.start
        left_fix, left_kind, left_conf = math.nan, "gap", 1.0
        for seam in sorted(by_face.get(i, []), key=lambda s: s.split):
            if seam.split - start < 4 or face.stop - seam.split < 4:
                continue
            out.append(fit_face(points, start, seam.split))
            fl.append(left_fix)
            kl.append(left_kind)
            cl.append(left_conf)
            fr.append(seam.y_m)
            kr.append("seam")
            cr.append(seam.confidence)
            start, left_fix, left_kind, left_conf = seam.split, seam.y_m, "seam", seam.confidence
        out.append(face if start == face.start else fit_face(points, start, face.stop))
        fl.append(left_fix)
        kl.append(left_kind)
        cl.append(left_conf)
        fr.append(math.nan)
        kr.append("gap")
        cr.append(1.0)
    # grooves: one point (the bottom) between two faces, deeper than both
    for i in range(len(out) - 1):
        left, right = out[i], out[i + 1]
        if right.start - left.stop != 1 or kr[i] == "seam":
            continue
        if points[left.stop - 1, 1] - points[right.start, 1] > GROOVE_SPAN_M:
            continue  # not touching: something far is seen between them
        k = left.stop
        y_b, dent = _groove_bottom(points, k)
        behind = points[k, 0] - max(left.depth_at(points[k, 1]), right.depth_at(points[k, 1]))
        if dent <= 0 or behind <= 0:
            continue
        # the face's depth line at each of its points (Face.depth_at's operations)
        line = left.x0_m + left.slope * (points[left.start : left.stop, 1] - left.y_mid_m)
        resid = points[left.start : left.stop, 0] - line
        sigma = max(1.4826 * float(median(np.abs(resid - median(resid)))), 2e-5)
        conf = float(1.0 - math.exp(-behind / (4 * sigma)))
        fr[i] = fl[i + 1] = y_b
        kr[i] = kl[i + 1] = "groove"
        cr[i] = cl[i + 1] = conf
    return out, Ends(np.array(fl), np.array(fr), tuple(kl), tuple(kr), np.array(cl), np.array(cr))
