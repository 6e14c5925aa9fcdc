"""Whether the width the fingers hold is the target's thickness.

The fingers measure a held book to a fraction of a millimetre; the camera's thickness of a
book may be several millimetres off (a missed boundary, a steep lean). When the catalogue
gives the book's thickness, the width held is checked against it (within the catalogue's
own error); otherwise against the camera's measurement.
"""

from __future__ import annotations

from typing import Any

from bookbot_bt.skills.support.causes import reject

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


def check_held(skill: Any, book: Any, width_m: float) -> str:
    """Why the width held is not ``book`` ("" when it is), by the skill's ``tolerance_m``
    and ``catalogue_tolerance_m``; when fingers and camera agree on the width but not the
    catalogue, ``book`` is another one, and is remembered as not the target."""
    tolerance_m = float(skill.params["tolerance_m"])
    wrong = held_mismatch(
        width_m,
        book.thickness_m,
        float(skill.read(EXPECTED_KEY, 0.0) or 0.0),
        tolerance_m=tolerance_m,
        catalogue_tolerance_m=float(skill.params["catalogue_tolerance_m"]),
    )
    if wrong and abs(width_m - book.thickness_m) <= tolerance_m:
        reject(skill, book)
    return wrong
