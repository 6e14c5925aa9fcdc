"""The book pose-feature that perception reports (SENSOR.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class BookPose:
    """One book whose spine the laser stripe crosses, in the camera frame C.

    Attributes:
        y_left: y (m) where the book's left spine edge crosses the laser line.
        y_right: the same for the right edge; ``y_left > y_right``.
        spine_x: depth (m) of the spine face at the laser line.
        lean: inclination (rad) in C's y-z plane, positive when the top is toward +y.
        thickness: the book's own thickness (m), ``(y_left - y_right) * cos(lean)``.
        partial: the image border cuts the book; its width is not the book's.
        col_left: rectified image column of the left edge at the stripe (px).
        col_right: the same for the right edge (px).
        row: rectified image row of the stripe at the spine's middle (px).
        kind_left, kind_right: what each boundary is (docs/perception.md): ``"gap"`` (the
            stripe ends at an empty space or a depth step), ``"groove"`` (touching rounded
            edges dent the stripe), ``"seam"`` (a straight spine-long line of the
            laser-off frame), ``"border"`` (the image border cuts the book).
        confidence_left, confidence_right: each boundary's evidence in [0, 1] (1 =
            strong); an ordering of evidence, not a calibrated probability.
        radius_left_m, radius_right_m: the edges' rounding estimated from the stripe.
        stripe: ``"ok"``, or ``"saturated"`` / ``"weak"`` when part of the stripe on
            the spine was unusable (burnt out, or too faint against the cover) and left
            out: the numbers come from the rest of it.
    """

    y_left: float
    y_right: float
    spine_x: float
    lean: float
    thickness: float
    partial: bool = False
    col_left: float = math.nan
    col_right: float = math.nan
    row: float = math.nan
    kind_left: str = "gap"
    kind_right: str = "gap"
    confidence_left: float = 1.0
    confidence_right: float = 1.0
    radius_left_m: float = math.nan
    radius_right_m: float = math.nan
    stripe: str = "ok"

    @property
    def y_center(self) -> float:
        """y (m) of the spine's middle at the laser line."""
        return 0.5 * (self.y_left + self.y_right)

    def to_json(self) -> dict[str, Any]:
        """The fields with units in the names, as `bookbot perceive --json` prints them."""
        return {
            "y_left_m": round(self.y_left, 6),
            "y_right_m": round(self.y_right, 6),
            "spine_x_m": round(self.spine_x, 6),
            "thickness_m": round(self.thickness, 6),
            "lean_deg": round(math.degrees(self.lean), 3),
            "partial": self.partial,
            "col_left_px": round(self.col_left, 2),
            "col_right_px": round(self.col_right, 2),
            "kind_left": self.kind_left,
            "kind_right": self.kind_right,
            "confidence_left": round(self.confidence_left, 3),
            "confidence_right": round(self.confidence_right, 3),
            "radius_left_mm": round(self.radius_left_m * 1e3, 2),
            "radius_right_mm": round(self.radius_right_m * 1e3, 2),
            "stripe": self.stripe,
        }
