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
        c, r, s = (np.asarray(a).tolist() for a in (cols, rows, signs))
        keys = list(zip(c, r, s, strict=True))
        todo = [i for i, key in enumerate(keys) if key not in self.lines]
        if todo:
            idx = np.array(todo)
            fit = fit_edge_slopes(grad, cols[idx], rows[idx], signs[idx])
            fitted = zip(
                fit.slope.tolist(),
                fit.col0.tolist(),
                fit.inliers.tolist(),
                fit.rms_px.tolist(),
                strict=True,
            )
            for i, values in zip(todo, fitted, strict=True):
                self.lines[keys[i]] = values
        got = [self.lines[key] for key in keys]
        if not got:
            z = np.zeros(0)
            return EdgeFit(z, z.copy(), np.zeros(0, np.int64), z.copy())
        slope, col0, inliers, rms = (list(column) for column in zip(*got, strict=True))
        return EdgeFit(
            np.array(slope, np.float64),
            np.array(col0, np.float64),
            np.array(inliers, np.int64),
            np.array(rms, np.float64),
        )

    def rounding(
        self, points: FloatArray, faces: list[Face], lean: FloatArray
    ) -> tuple[Rounding, Rounding]:
        """:func:`fit_rounding` of the faces, fitting only faces (and leans) not seen."""
        keys = list(zip(faces, np.asarray(lean, np.float64).tolist(), strict=True))
        todo = [i for i, key in enumerate(keys) if key not in self.roundings]
        if todo:
            left, right = fit_rounding(
                points, [faces[i] for i in todo], np.asarray(lean, np.float64)[todo]
            )
            fitted = zip(
                left.radius_m.tolist(),
                left.offset_m.tolist(),
                left.bent.tolist(),
                right.radius_m.tolist(),
                right.offset_m.tolist(),
                right.bent.tolist(),
                strict=True,
            )
            for i, values in zip(todo, fitted, strict=True):
                self.roundings[keys[i]] = values
        got = [self.roundings[key] for key in keys]
        if not got:
            z = np.zeros(0)
            empty = Rounding(z, z.copy(), np.zeros(0, bool))
            return empty, empty
        r_l, o_l, b_l, r_r, o_r, b_r = (list(column) for column in zip(*got, strict=True))
        return (
            Rounding(np.array(r_l, np.float64), np.array(o_l, np.float64), np.array(b_l, bool)),
            Rounding(np.array(r_r, np.float64), np.array(o_r, np.float64), np.array(b_r, bool)),
        )
