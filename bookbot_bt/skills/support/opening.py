"""How wide the fingers open for a book: its thickness plus a margin, within the gripper.

The margin is the clearance the two fingers leave beside the book before they swing down
(half on each side). A finger that lands more than the sim's and the paper's 2 mm on a
book's top edge tips it, and a tipped book slips out of the grasp once it leaves the board;
the wavering hand misses by up to 5 mm, so the fingers open wide, as far as the gripper
allows. A recovery after a finger landed on a spine widens it further (``WIDEN_KEY``).

Where the gap beside the book is wide, `entry_between` puts the finger farther from it,
centred in the gap (`clearance_m`), so that a larger miss still clears the book's edge, and
the gripper's centre shifts toward the wider gap.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Blackboard key of the extra opening a recovery asks the next attempt for (m).
WIDEN_KEY = "/fetch/widen_m"

#: Left free below the gripper's widest opening (m).
SPARE_M = 0.0005


def opening_margin_m(thickness_m: float, margin_m: float, max_width_m: float) -> float:
    """The margin that can be used: ``margin_m``, less what would exceed ``max_width_m``.

    Never negative: a book thicker than the gripper opens is refused by whoever plans.
    """
    return max(0.0, min(margin_m, max_width_m - SPARE_M - thickness_m))


@dataclass(frozen=True)
class Entry:
    """Where the fingers enter beside a book: each inner face's clearance from the book's
    face on its side (m), perpendicular to the faces, and the gaps they were chosen from
    (None: no neighbour seen on that side)."""

    left_m: float
    right_m: float
    gap_left_m: float | None
    gap_right_m: float | None

    @property
    def margin_m(self) -> float:
        """The opening beyond the book's thickness."""
        return self.left_m + self.right_m

    @property
    def shift_m(self) -> float:
        """How far the gripper's centre lies left (+y) of the book's centre."""
        return 0.5 * (self.left_m - self.right_m)

    def describe(self) -> str:
        def gap(g: float | None) -> str:
            return "open" if g is None else f"{g * 1e3:.1f} mm"

        return (
            f"fingers {self.left_m * 1e3:.1f} / {self.right_m * 1e3:.1f} mm off the book"
            f" (gaps {gap(self.gap_left_m)} / {gap(self.gap_right_m)})"
        )


def clearance_m(
    gap_m: float | None,
    *,
    finger_m: float,
    edge_m: float,
    tip_m: float,
    least_m: float,
    most_m: float,
) -> float:
    """A finger's clearance from the book it takes, for a gap ``gap_m`` to the neighbour.

    A finger that misses by e toward the book lands on its top edge once e exceeds the
    clearance c plus ``edge_m`` (what still slides off the rounded edge into the gap) and
    tips it; one that misses away from it lands ``c + finger_m - gap + e`` on the
    neighbour, and on its top (pressing it back) once that exceeds ``tip_m``. The
    clearance that tolerates the same miss both ways is ``(gap + tip_m - finger_m -
    edge_m) / 2``: the finger centred in the gap, a little toward the neighbour. A book
    tipped by a finger slips out of the grasp and falls, which ends the fetch, where a
    press is felt and retried, so the clearance is never less than ``least_m`` (half the
    opening's margin); a wide gap gives up to ``most_m``. With no neighbour seen,
    ``least_m``.
    """
    if gap_m is None:
        return least_m
    balanced = 0.5 * (gap_m + tip_m - finger_m - edge_m)
    return max(least_m, min(most_m, balanced))


def entry_between(
    gap_left_m: float | None,
    gap_right_m: float | None,
    *,
    finger_m: float,
    edge_m: float,
    tip_m: float,
    least_m: float,
    most_m: float,
    room_m: float = float("inf"),
) -> Entry:
    """The `Entry` for the gaps on both sides (`clearance_m` on each), the two within
    ``room_m`` (what the gripper opens beyond the book): the wider one gives way first."""
    kw = dict(finger_m=finger_m, edge_m=edge_m, tip_m=tip_m, least_m=least_m, most_m=most_m)
    left, right = clearance_m(gap_left_m, **kw), clearance_m(gap_right_m, **kw)
    excess = left + right - max(0.0, room_m)
    if excess > 0.0:
        wide = min(excess, abs(left - right))
        if left > right:
            left -= wide
        else:
            right -= wide
        left, right = left - 0.5 * (excess - wide), right - 0.5 * (excess - wide)
    return Entry(max(0.0, left), max(0.0, right), gap_left_m, gap_right_m)
