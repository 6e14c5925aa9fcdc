"""Closing the fingers on what lies between them, and whether the grasp holds.

The fingers close symmetrically. From every sample of each plate's inner face a ray runs
toward the other finger; the books those rays meet within the opening are what the
fingers close on. Each finger travels until its first contact; a book touched first is
slid toward the other finger until both touch (books are not set firmly), so the final
opening is the opening minus both fingers' free travel. A finger's contact patch is the
area of its inner face whose rays meet a book within ``compliance_m`` of the first
contact (the pads' give), so a book tilted against the pads, or caught only at a corner,
gives a small patch.

A grasp is *clean* when both patches are at least ``min_patch_m2`` (the world adds: no
finger tipped the book during this approach, and the pads' friction ``2 * friction *
force`` carries the weight); it then holds, two books squeezed together as a stack. Any
other grasp is *off-centre*: the board still carries the book, but once the book leaves
the board it slips out of the fingers and falls.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.contact import PlateSamples
from bookbot_bt.drivers.sim.geometry import FloatArray, invert

#: The pads' give: points within this of the first contact touch too, m.
COMPLIANCE_M = 0.001
#: A book this close to the far finger's inner face is beside it, not between, m.
BESIDE_M = 0.0005
#: Gravity, m/s^2.
GRAVITY = 9.81


@dataclass(frozen=True)
class GripResult:
    """What closing the fingers found.

    Attributes:
        books: the books between the fingers (empty: closed on nothing).
        width_m: the opening at which both fingers touch (0 when nothing is between).
        travel_left_m, travel_right_m: each finger's free travel before its contact.
        patch_left_m2, patch_right_m2: contact patch of each finger.
    """

    books: tuple[SimBook, ...]
    width_m: float
    travel_left_m: float
    travel_right_m: float
    patch_left_m2: float
    patch_right_m2: float

    def clean(self, min_patch_m2: float) -> bool:
        """Something between the fingers and both patches large enough.

        Two books squeezed together count too: they come out as a stack (a wrong grasp
        that only a check of the width can tell).
        """
        return (
            bool(self.books)
            and self.patch_left_m2 >= min_patch_m2
            and self.patch_right_m2 >= min_patch_m2
        )


def ray_hits(book: SimBook, origins: FloatArray, direction: FloatArray) -> FloatArray:
    """Distance along ``direction`` from each origin to the book's box (inf: a miss)."""
    T = invert(book.T_shelf_book)
    o = origins @ T[:3, :3].T + T[:3, 3]
    d = T[:3, :3] @ direction
    lo = np.array([0.0, -book.thickness_m / 2, 0.0])
    hi = np.array([book.depth_m, book.thickness_m / 2, book.height_m])
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo - o) / d
        t2 = (hi - o) / d
    flat = np.abs(d) < 1e-12
    inside_slab = (o >= lo) & (o <= hi)
    t_near = np.where(flat, np.where(inside_slab, -np.inf, np.inf), np.minimum(t1, t2))
    t_far = np.where(flat, np.where(inside_slab, np.inf, -np.inf), np.maximum(t1, t2))
    enter = t_near.max(axis=1)
    leave = t_far.min(axis=1)
    hit = (enter <= leave) & (leave >= 0.0)
    out: FloatArray = np.where(hit, np.maximum(enter, 0.0), np.inf)
    return out


def close_on(
    books: list[SimBook], left: PlateSamples, right: PlateSamples, opening_m: float
) -> GripResult:
    """Close the fingers from ``opening_m`` on ``books`` (the board's books, shelf frame)."""
    hits_left = np.full(len(left.inner), np.inf)
    hits_right = np.full(len(right.inner), np.inf)
    between: list[SimBook] = []
    for book in books:
        a = ray_hits(book, left.inner, left.inward)
        b = ray_hits(book, right.inner, right.inward)
        # a book that only touches the other finger's inner face is not between them
        reach = opening_m - BESIDE_M
        a = np.where(a <= reach, a, np.inf)
        b = np.where(b <= reach, b, np.inf)
        if np.any(np.isfinite(a)) or np.any(np.isfinite(b)):
            between.append(book)
            hits_left = np.minimum(hits_left, a)
            hits_right = np.minimum(hits_right, b)
    if not between:
        return GripResult((), 0.0, opening_m / 2, opening_m / 2, 0.0, 0.0)
    travel_left = float(hits_left.min()) if np.any(np.isfinite(hits_left)) else opening_m
    travel_right = float(hits_right.min()) if np.any(np.isfinite(hits_right)) else opening_m
    width = max(0.0, opening_m - travel_left - travel_right)
    if not (np.any(np.isfinite(hits_left)) and np.any(np.isfinite(hits_right))):
        # one finger meets the books, the other reaches past them: they are squeezed
        # against nothing but the other pad's edge; take their own thickness
        one_side = min(travel_left, travel_right)
        width = max(0.0, min(opening_m - one_side, sum(b.thickness_m for b in between)))
    patch_left = float(np.count_nonzero(hits_left <= travel_left + COMPLIANCE_M)) * left.cell_m2
    patch_right = float(np.count_nonzero(hits_right <= travel_right + COMPLIANCE_M)) * right.cell_m2
    if not np.any(np.isfinite(hits_left)):
        patch_left = 0.0
    if not np.any(np.isfinite(hits_right)):
        patch_right = 0.0
    return GripResult(tuple(between), width, travel_left, travel_right, patch_left, patch_right)


def carries(
    mass_kg: float, force_n: float, friction: float, accel_mps2: FloatArray | None = None
) -> bool:
    """Whether two pads squeezing with ``force_n`` carry a book of ``mass_kg`` while the
    hand accelerates by ``accel_mps2`` (world frame): their friction ``2 friction force``
    must beat the book's weight and its inertia together, ``m |a + g z|`` (a turn's
    centripetal and tangential loads, a start or a stop)."""
    load = np.array([0.0, 0.0, GRAVITY])
    if accel_mps2 is not None:
        load = load + accel_mps2
    return 2.0 * friction * force_n >= mass_kg * float(np.linalg.norm(load))
