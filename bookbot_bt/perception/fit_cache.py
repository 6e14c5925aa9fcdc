"""Reuse of per-edge fits across the pipeline's passes over one frame pair.

`analyse` fits the faces' edges up to three times (before and after joining broken
stripes, and after seams split faces); most faces and edges are the same each time. The
edge-line fit (:func:`~bookbot_bt.perception.inclination.fit_edge_slopes`) is per edge
and the rounding fit (:func:`~bookbot_bt.perception.rounding.fit_rounding`) per face,
each independent of the others in its batch, so a result computed once for the same
inputs is exact: only edges and faces not seen before are fitted. One cache belongs to
one frame pair (its points and gradient image); it is never shared across frames.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face
from bookbot_bt.perception.inclination import EdgeFit, fit_edge_slopes
from bookbot_bt.perception.rounding import Rounding, fit_rounding

FloatArray = NDArray[np.float64]
LineKey = tuple[float, float, float]
LineFit = tuple[float, float, int, float]
RoundKey = tuple[Face, float]
RoundFit = tuple[float, float, bool, float, float, bool]


@dataclass
class FitCache:
    """Edge-line and rounding fits of one frame pair, keyed by their exact inputs."""

    lines: dict[LineKey, LineFit] = field(default_factory=dict)
    roundings: dict[RoundKey, RoundFit] = field(default_factory=dict)

    def edge_slopes(
        self, grad: NDArray[np.float32], cols: FloatArray, rows: FloatArray, signs: FloatArray
    ) -> EdgeFit:
        """:func:`fit_edge_slopes` of the edges, fitting only those not seen before."""
        keys = [(float(c), float(r), float(s)) for c, r, s in zip(cols, rows, signs, strict=True)]
        todo = [i for i, key in enumerate(keys) if key not in self.lines]
        if todo:
            idx = np.array(todo)
            fit = fit_edge_slopes(grad, cols[idx], rows[idx], signs[idx])
            for j, i in enumerate(todo):
                self.lines[keys[i]] = (
                    float(fit.slope[j]),
                    float(fit.col0[j]),
                    int(fit.inliers[j]),
                    float(fit.rms_px[j]),
                )
        got = [self.lines[key] for key in keys]
        return EdgeFit(
            np.array([g[0] for g in got], np.float64),
            np.array([g[1] for g in got], np.float64),
            np.array([g[2] for g in got], np.int64),
            np.array([g[3] for g in got], np.float64),
        )

    def rounding(
        self, points: FloatArray, faces: list[Face], lean: FloatArray
    ) -> tuple[Rounding, Rounding]:
        """:func:`fit_rounding` of the faces, fitting only faces (and leans) not seen."""
        keys = [(face, float(a)) for face, a in zip(faces, lean, strict=True)]
        todo = [i for i, key in enumerate(keys) if key not in self.roundings]
        if todo:
            left, right = fit_rounding(
                points, [faces[i] for i in todo], np.asarray(lean, np.float64)[todo]
            )
            for j, i in enumerate(todo):
                self.roundings[keys[i]] = (
                    float(left.radius_m[j]),
                    float(left.offset_m[j]),
                    bool(left.bent[j]),
                    float(right.radius_m[j]),
                    float(right.offset_m[j]),
                    bool(right.bent[j]),
                )
        got = [self.roundings[key] for key in keys]
        return (
            Rounding(
                np.array([g[0] for g in got], np.float64),
                np.array([g[1] for g in got], np.float64),
                np.array([g[2] for g in got], bool),
            ),
            Rounding(
                np.array([g[3] for g in got], np.float64),
                np.array([g[4] for g in got], np.float64),
                np.array([g[5] for g in got], bool),
            ),
        )
