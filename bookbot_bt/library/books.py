"""Books listed in the library map (the simulation generates the others from its seed)."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The sizes the paper handles (section 2.1): A5 to A4, at most 50 mm thick and 400 g.
MIN_HEIGHT_M = 0.200
MAX_HEIGHT_M = 0.310
MIN_DEPTH_M = 0.140
MAX_DEPTH_M = 0.225
MIN_THICKNESS_M = 0.008
MAX_THICKNESS_M = 0.050
MAX_MASS_KG = 0.400


@dataclass(frozen=True)
class BookSpec:
    """One book as it stands on a board.

    Attributes:
        thickness_m: along the shelf's y axis (spine width).
        height_m: along z when upright.
        depth_m: from the spine face to the fore-edge, along the shelf's x axis.
        mass_kg: at most 0.4 kg.
        gap_m: free space to the book (or wall) on its left, measured at the board for an
            upright book; ignored for a leaning one, which rests on its left neighbour.
        lean: inclination in rad (SENSOR.md sign: positive when the top is further to the
            left, +y). A book leans against the neighbour on the side it leans toward.
        spine_x_m: x of the spine face in the shelf frame (negative: protrudes over the
            board's front edge).
        title: a label; the simulation also gives every book a stable id.
    """

    thickness_m: float
    height_m: float
    depth_m: float
    mass_kg: float = 0.25
    gap_m: float = 0.0
    lean: float = 0.0
    spine_x_m: float = 0.0
    title: str = ""

    def problems(self) -> list[str]:
        """What is out of the paper's range, one message per problem (empty: none)."""
        found = []
        if not MIN_THICKNESS_M <= self.thickness_m <= MAX_THICKNESS_M:
            found.append(f"thickness_mm must be 8 to 50, got {self.thickness_m * 1e3:g}")
        if not MIN_HEIGHT_M <= self.height_m <= MAX_HEIGHT_M:
            found.append(f"height_mm must be 200 to 310, got {self.height_m * 1e3:g}")
        if not MIN_DEPTH_M <= self.depth_m <= MAX_DEPTH_M:
            found.append(f"depth_mm must be 140 to 225, got {self.depth_m * 1e3:g}")
        if not 0.0 < self.mass_kg <= MAX_MASS_KG:
            found.append(f"mass_g must be above 0 and at most 400, got {self.mass_kg * 1e3:g}")
        if self.gap_m < 0.0:
            found.append(f"gap_mm must not be negative, got {self.gap_m * 1e3:g}")
        if abs(self.lean) > math.radians(30.0):
            found.append(f"lean_deg must be within +-30, got {math.degrees(self.lean):g}")
        return found
