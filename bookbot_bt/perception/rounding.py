"""Each spine edge's rounding, estimated from the stripe's points on its arc.

A spine edge rounded with radius r bends the spine face back: beyond the tangent point,
at lateral distance a (in the book's own cross-section), the surface lies
``f = r - sqrt(r**2 - a**2)`` behind the face's depth line. The stripe follows the arc
until the laser grazes it, so the last points of a face trace part of that circle. In
the laser plane a book leaning by ``lean`` is cut obliquely, which stretches lateral
distances by ``1 / cos(lean)``; depths stay.

:func:`fit_rounding` tries every radius on a grid from 0 to ``MAX_RADIUS_M`` and places
the tangent where the arc's points agree (the median of the tangent each point implies);
the radius with the least squared residual over the end's points wins. The true (unrounded)
edge lies ``r / cos(lean)`` beyond the tangent. When no point bends away by more than the
noise, the stripe ran flat to its end: a sharp edge (r = 0), and the edge lies half a
point spacing beyond the last point. No radius is assumed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face

FloatArray = NDArray[np.float64]

MAX_RADIUS_M = 0.0065
RADII_M = np.linspace(0.0, MAX_RADIUS_M, 27)
#: Points of an end that take part in the fit.
END_POINTS = 16
#: A point bends away when it lies this many noise sigmas behind the face line.
BEND_SIGMAS = 3.0
MIN_BEND_M = 6e-5
#: The end points left out of the fit: blurred together with what lies beyond the edge.
SKIP_END = 1


@dataclass(frozen=True)
class Rounding:
    """Per face end (n of them): the estimated radius and how far beyond the end point
    the true edge lies, both in m (the offset along y in the laser plane, outward)."""

    radius_m: FloatArray
    offset_m: FloatArray
    bent: NDArray[np.bool_]


def fit_ends(
    points: FloatArray, faces: list[Face], lean: FloatArray, cos: FloatArray | None = None
) -> tuple[Any, ...]:
    """The kernel's fit of both ends of every face (left ends first, then right ends;
    :func:`bookbot_bt.perception.kernels.rounding.rounding_kernel`): per end the errors
    and tangents per radius, whether it bends, its noise and spacing, the picked radius's
    index and its tangent. ``cos`` is the leans' stretch ``max(cos(lean), 0.3)`` when the
    caller has it."""
    from bookbot_bt.perception.kernels.rounding import rounding_kernel

    if cos is None:
        cos = np.maximum(np.cos(lean), 0.3)
    out: tuple[Any, ...] = rounding_kernel(
        np.ascontiguousarray(points, np.float64),
        np.array([f.start for f in faces], np.int64),
        np.array([f.stop for f in faces], np.int64),
        np.array([f.x0_m for f in faces], np.float64),
        np.array([f.slope for f in faces], np.float64),
        np.array([f.y_mid_m for f in faces], np.float64),
        np.concatenate([cos, cos]),
        RADII_M,
        END_POINTS,
        BEND_SIGMAS,
        MIN_BEND_M,
        SKIP_END,
    )
    return out


def fit_rounding(
    points: FloatArray, faces: list[Face], lean: FloatArray
) -> tuple[Rounding, Rounding]:
    """The rounding of the faces' left and right ends, given their leans.

    A book's two spine edges share one binding, so when both ends bend, one radius is
    fitted to both (each end with its own tangent); an end that does not bend is sharp.
    """
    n = len(faces)
    if n == 0:
        z = np.zeros(0)
        empty = Rounding(z, z.copy(), np.zeros(0, bool))
        return empty, empty
    lean = np.asarray(lean, np.float64)
    cos = np.maximum(np.cos(lean), 0.3)
    _, _, bent, _, spacing, best, tangent = fit_ends(points, faces, lean, cos)
    out = []
    for side in (slice(0, n), slice(n, 2 * n)):
        radius = RADII_M[best[side]]
        offset = radius / cos - tangent[side]
        out.append(
            Rounding(
                np.where(bent[side], radius, 0.0),
                np.where(bent[side], np.maximum(offset, 0.0), 0.5 * spacing[side]),
                bent[side],
            )
        )
    return out[0], out[1]
