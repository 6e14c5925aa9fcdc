"""Whether the width the fingers hold is the target's thickness.

The fingers measure a held book to a fraction of a millimetre; the camera's thickness of a
book may be several millimetres off (a missed boundary, a steep lean). When the catalogue
gives the book's thickness, the width held is checked against it (within the catalogue's
own error); otherwise against the camera's measurement.
"""

from __future__ import annotations

#: Blackboard key of the catalogue's thickness of the target (m; 0 when none was given).
EXPECTED_KEY = "/target/expected_m"


def held_mismatch(
    width_m: float,
    measured_m: float,
    expected_m: float,
    *,
    tolerance_m: float,
    catalogue_tolerance_m: float,
) -> str:
    """Why ``width_m`` held is not the target ("" when it is)."""
    if expected_m > 0.0:
        if abs(width_m - expected_m) <= catalogue_tolerance_m:
            return ""
        return f"holding {width_m * 1e3:.1f} mm, the catalogue's book is {expected_m * 1e3:.1f} mm"
    if abs(width_m - measured_m) <= tolerance_m:
        return ""
    return f"holding {width_m * 1e3:.1f} mm, the book is {measured_m * 1e3:.1f} mm"
