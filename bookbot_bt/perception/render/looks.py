"""How a book's spine looks: cover albedo, gloss, print and title (`BookLook`).

A look is drawn once per book (:meth:`BookLook.sample`) and kept with it, so that a book
looks the same in every frame; :meth:`BookLook.apply` gives the book with that look. With
the ``"appearance"`` factor covers are black, white, grey or coloured (as grey levels),
a third of them glossy, many printed (``texture.PATTERNS``) and some with worn edges;
without it, grey matte covers as the plain renderer draws them. ``"titles"`` gives each
book a title of real words (a catalogue's titles are given the same way, through
``BookBox(title=...)``); :func:`series_murals` prints across neighbouring spines.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.perception.render.scene import BookBox
from bookbot_bt.perception.render.texture import PATTERNS, Mural

WORDS = (
    "THE HISTORY OF ROME",
    "A TALE OF TWO CITIES",
    "ANALYSIS II",
    "ROBOT VISION",
    "WAR AND PEACE",
    "COLLECTED POEMS",
    "THE ORIGIN OF SPECIES",
    "LINEAR ALGEBRA",
    "MOBY DICK",
    "ATLAS OF BIRDS",
    "MIDDLEMARCH",
    "OPTICS",
    "IL NOME DELLA ROSA",
    "DIE VERWANDLUNG",
    "VOLUME III",
)


@dataclass(frozen=True)
class BookLook:
    """A spine's look: fields of :class:`BookBox` besides its geometry."""

    albedo: float = 0.39
    gloss: float = 0.0
    pattern: str = "plain"
    edge_shade: float = 1.0
    title: str | None = None

    @classmethod
    def sample(cls, rng: np.random.Generator, factors: Iterable[str] = ("appearance",)) -> BookLook:
        """A look drawn with the appearance and title factors among ``factors``."""
        on = set(factors)
        kind = rng.uniform()
        draws: dict[str, Any] = {
            "grey": float(np.clip(rng.normal(0.39, 0.06), 0.25, 0.6)),
            "black": float(rng.uniform(0.03, 0.08)),
            "white": float(rng.uniform(0.7, 0.88)),
            "colour": float(rng.uniform(0.12, 0.6)),
            "gloss": float(rng.uniform(0.3, 1.0)) if rng.uniform() < 0.35 else 0.0,
            "pattern": str(rng.choice(PATTERNS, p=[0.4, 0.2, 0.1, 0.15, 0.15])),
            "edge": float(rng.uniform(0.45, 0.95)) if rng.uniform() < 0.4 else 1.0,
            "title": str(rng.choice(WORDS)),
        }
        if "appearance" in on:
            if kind < 0.15:
                albedo = draws["black"]
            elif kind < 0.3:
                albedo = draws["white"]
            elif kind < 0.6:
                albedo = draws["colour"]
            else:
                albedo = draws["grey"]
            look = cls(albedo, float(draws["gloss"]), str(draws["pattern"]), float(draws["edge"]))
        else:
            look = cls(float(draws["grey"]))
        if "titles" in on:
            look = dataclasses.replace(look, title=str(draws["title"]))
        return look

    def apply(self, book: BookBox) -> BookBox:
        """The same book (pose, size, profile, title seed) with this look."""
        return BookBox(
            book.T_shelf_book,
            book.thickness_m,
            book.height_m,
            book.depth_m,
            book.edge_radius_m,
            self.albedo,
            book.title_seed,
            title=self.title if self.title is not None else book.title,
            gloss=self.gloss,
            pattern=self.pattern,
            edge_shade=self.edge_shade,
        )


def series_murals(
    books: tuple[BookBox, ...], rng: np.random.Generator, probability: float = 0.5
) -> tuple[Mural, ...]:
    """Prints across runs of 2 to 5 neighbouring upright books (a series' banner, a box
    set's title), each run with ``probability``; dark or light ink, 12 to 30 mm tall."""
    out: list[Mural] = []
    i = 0
    while i < len(books) - 1:
        run = int(rng.integers(2, 6))
        group = books[i : i + run]
        i += run
        if rng.uniform() >= probability or len(group) < 2:
            continue
        corners = np.vstack([b.corners() for b in group])
        top = float(min(b.corners()[:, 2].max() for b in group))
        height = float(rng.uniform(0.012, 0.03))
        z0 = float(rng.uniform(0.03, max(top - height - 0.01, 0.031)))
        ink = float(rng.choice([0.4, 1.8]))
        text = " ".join(str(rng.choice(WORDS)).split()[:2])
        out.append(
            Mural(
                float(corners[:, 1].max()),
                float(corners[:, 1].min()),
                z0,
                z0 + height,
                text,
                ink,
            )
        )
    return tuple(out)
