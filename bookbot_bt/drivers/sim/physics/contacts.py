"""Who touches whom in the physics world: the books between the fingers, those on the floor.

MuJoCo's contacts are read as a graph of bodies; those found near but apart (the world's
look-ahead with a margin, `materials.CLEARANCE_M`) are not contacts yet and are left out.
A book is held when the fingers squeeze: it touches a finger pad, and the books touching
the pads reach from one finger to the other (directly, or through a book they both
touch). A book lies on the floor when it touches the floor.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

#: A contact this close (or overlapping) is a touch, m.
TOUCH_M = 1e-4


@dataclass(frozen=True)
class ContactSets:
    """The books (body ids) the contacts of one state put in the hand or on the floor.

    Attributes:
        left, right: books touching the left or right finger pad.
        held: books between the fingers (both pads reached); empty when the fingers do not
            both touch the same group.
        floor: books touching the floor.
        pinched: held books touching both pads themselves.
        touching: for each held book, the other bodies it touches (not fingers, not held).
    """

    left: frozenset[int]
    right: frozenset[int]
    held: frozenset[int]
    floor: frozenset[int]
    pinched: frozenset[int]
    touching: frozenset[int]


def contact_sets(
    model: Any, data: Any, books: frozenset[int], left_body: int, right_body: int, floor_geom: int
) -> ContactSets:
    """Classify the state's contacts (``books``: the books' body ids)."""
    n = int(data.ncon)
    left: set[int] = set()
    right: set[int] = set()
    floor: set[int] = set()
    pairs: list[tuple[int, int]] = []
    if n:
        touching = np.asarray(data.contact.dist[:n]) < TOUCH_M
        geoms = np.asarray(data.contact.geom[:n])[touching]
        bodies = model.geom_bodyid[geoms]
        for (g1, g2), (b1, b2) in zip(geoms.tolist(), bodies.tolist(), strict=True):
            for a, b, ga in ((b1, b2, g1), (b2, b1, g2)):
                if b not in books:
                    continue
                if a == left_body:
                    left.add(b)
                elif a == right_body:
                    right.add(b)
                elif ga == floor_geom:
                    floor.add(b)
            pairs.append((int(b1), int(b2)))
    held: set[int] = set()
    if left and right:
        if left & right:
            held |= left & right
        for a, b in pairs:
            if (a in left and b in right) or (b in left and a in right):
                held |= {a, b}
        if not held:
            held = {
                k
                for k in books
                if any((k, x) in pairs or (x, k) in pairs for x in left)
                and any((k, x) in pairs or (x, k) in pairs for x in right)
            }
            if held:
                held |= left | right
    others: set[int] = set()
    for a, b in pairs:
        if a in held and b not in held and b not in (left_body, right_body):
            others.add(b)
        if b in held and a not in held and a not in (left_body, right_body):
            others.add(a)
    return ContactSets(
        left=frozenset(left),
        right=frozenset(right),
        held=frozenset(held),
        floor=frozenset(floor),
        pinched=frozenset(left & right),
        touching=frozenset(others),
    )
