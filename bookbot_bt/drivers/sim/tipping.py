"""Whether a row's leaning books can stand: the static tip-over check of a chain of books.

A book leaning by ``lean`` rests on its bottom corner on the leaning side and on what it
leans against. About that corner its weight turns it further with a moment of

    m g (h/2 sin(lean) - t/2 cos(lean))

(negative below ``atan(t/h)``: the centre of mass is over the base, and the book rights
itself). That moment is carried by the contact with its prop as a horizontal push at some
height; a push of F at height z turns any book of the row about any point of the board by
F z, so the moment passes from book to book: each prop takes it, turns about its own far
bottom corner, and passes on what its own weight does not resist, that is the load
plus ``m g (h/2 sin(phi) - t/2 cos(phi))`` where ``phi`` is how far the prop leans toward
the push once it reaches its next support (its own lean that way, if any, plus the tilt
that closes the gap to the next book or the side panel). A prop whose weight resists the
load where it stands holds it; one that does not turns, resisting less the further it
turns, until it meets its next support. The chain stands when a prop holds or the load
reaches the side panel through props that touch (within `SETTLE_TILT_RAD` of tilt);
otherwise a prop falls toward a support far away and the row is not at rest: the props
tip like dominoes. A free-standing book of 20 mm and 0.2 kg resists 2 mNm/g
(m t/2); a 0.3 kg, 0.25 m book leaning 20 deg pushes 8.6 mNm/g (with its 30 mm): it
topples the thin one unless the neighbours beyond it (or the panel) hold.

Friction between the covers (paper on paper) helps: at each contact it carries part of
the pushing book's weight and presses the pushed book's near face down. Checked against
MuJoCo's settling of the generated rows (the figures are in docs/simulation.md).
`bookbot_bt.drivers.sim.books` uses it so that no generated row is one that cannot stand,
and `bookbot_bt.drivers.sim.settle` so that a book falling onto a prop that cannot hold it
pushes that prop over too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np

from bookbot_bt.drivers.sim.geometry import FloatArray, extent_at, lean_of, section

#: A prop that must tilt more than this to reach its next support (a book or the panel)
#: cannot hold the load where it stands: it tips (and the row is not at rest), rad.
SETTLE_TILT_RAD = math.radians(2.0)
#: The margin a generated row keeps: its props must resist this many times the leaning
#: books' moments. A row at the very edge stands in statics but falls at the least touch
#: (MuJoCo's rows, settling from their generated poses, do); a shelved row has margin.
SAFETY = 1.5


class Standing(Protocol):
    """What the check needs of a book: its size, its mass and its pose on the board."""

    thickness_m: float
    height_m: float
    mass_kg: float
    T_shelf_book: FloatArray


def overturn_kgm(mass_kg: float, height_m: float, thickness_m: float, lean: float) -> float:
    """The weight's moment turning a book further over its leaning corner, per g (kg m).

    ``lean`` is toward the side it rests on (rad); negative results right it.
    """
    return mass_kg * (0.5 * height_m * math.sin(lean) - 0.5 * thickness_m * math.cos(lean))


def self_standing_rad(height_m: float, thickness_m: float) -> float:
    """The lean below which a book's centre of mass is over its base (it rights itself)."""
    return math.atan2(thickness_m, height_m)


def _gap_m(book: Standing, other: Standing | None, side: float, panel_y_m: float) -> float:
    """How far ``book``'s top must move toward ``side`` to meet ``other`` (or the panel)."""
    poly = section(book.T_shelf_book, book.thickness_m, book.height_m)
    top = float(poly[:, 1].max())
    if other is None:
        far = float(poly[:, 0].max()) if side > 0 else float(poly[:, 0].min())
        return max(0.0, side * (panel_y_m - far))
    other_poly = section(other.T_shelf_book, other.thickness_m, other.height_m)
    z = np.array([min(top, float(other_poly[:, 1].max())) * 0.9])
    low, high = extent_at(poly, z)
    other_low, other_high = extent_at(other_poly, z)
    gap = float(other_low[0] - high[0]) if side > 0 else float(low[0] - other_high[0])
    return max(0.0, gap) if math.isfinite(gap) else 0.0


def falling_prop(
    row: Sequence[Standing],
    index: int,
    half_length_m: float,
    friction: float = 0.0,
    safety: float = SAFETY,
) -> int | None:
    """The index in ``row`` of the prop that ``row[index]``'s lean pushes over (None: the
    props, or the panel, hold it where they stand).

    ``row`` is the board's standing books from left (+y) to right; ``row[index]`` leans
    and pushes its props with ``safety`` times its moment. ``friction`` is the covers'
    coefficient (paper on paper): at each contact it carries part of the pushing book's
    weight and presses the pushed book's near face down, which helps it stand. A prop
    falls when it cannot resist and its next support is more than `SETTLE_TILT_RAD` of
    tilt away.
    """
    load, k = _chain(row, index, half_length_m, friction, safety)
    return k if load > 0.0 else None


def _chain(
    row: Sequence[Standing], index: int, half_length_m: float, friction: float, safety: float
) -> tuple[float, int]:
    """The moment (per g, kg m) the chain leaves unresisted (0: it stands), and the index
    of the prop where it ended."""
    book = row[index]
    lean = abs(lean_of(book.T_shelf_book))
    side = 1.0 if lean_of(book.T_shelf_book) > 0 else -1.0
    step = -1 if side > 0 else 1
    own = safety * overturn_kgm(book.mass_kg, book.height_m, book.thickness_m, lean)
    k = index + step
    if own <= 0.0 or not 0 <= k < len(row):
        return 0.0, k  # it stands on its own, or leans on the side panel
    # the push on the first prop: at the leaning book's top corner (or the prop's top)
    z = max(1e-3, min(book.height_m * math.cos(lean), row[k].height_m))
    push = own / (z + friction * z * math.tan(lean))  # horizontal force per g, kg
    while 0 <= k < len(row):
        prop = row[k]
        nxt = k + step
        other = row[nxt] if 0 <= nxt < len(row) else None
        phi = max(0.0, side * lean_of(prop.T_shelf_book))
        load = push * (z - friction * prop.thickness_m)
        if load + overturn_kgm(prop.mass_kg, prop.height_m, prop.thickness_m, phi) <= 0.0:
            return 0.0, k  # the prop's weight holds the load where it stands
        # it tips until it meets its next support, resisting less the further it turns
        tilt = math.atan2(_gap_m(prop, other, side, side * half_length_m), prop.height_m)
        load += overturn_kgm(prop.mass_kg, prop.height_m, prop.thickness_m, phi + tilt)
        if tilt > SETTLE_TILT_RAD:
            return max(load, 1e-9), k  # that support is far: the prop falls over
        if load <= 0.0:
            return 0.0, k
        z = max(1e-3, min(prop.height_m, other.height_m if other is not None else prop.height_m))
        push = load / z
        k = nxt
    return 0.0, k  # the side panel holds


def stands(
    row: Sequence[Standing],
    index: int,
    half_length_m: float,
    friction: float = 0.0,
    safety: float = SAFETY,
) -> bool:
    """Whether ``row[index]``'s props hold its lean (an upright book always stands)."""
    if abs(lean_of(row[index].T_shelf_book)) < math.radians(1.0):
        return True
    return _chain(row, index, half_length_m, friction, safety)[0] <= 0.0
