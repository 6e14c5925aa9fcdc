"""Scoring located books against the renderer's ground truth (tests and benchmark).

A true book that is fully in view is found when a non-partial located book covers more
than half of the narrower of the two; a located non-partial book that covers no fully
visible true book is a phantom. Edges hidden from the camera by a protruding neighbour
are left out of the boundary and thickness errors (SENSOR.md).

A book the stripe does not measure (it is missing on a black spine or burnt out on a
white one: :func:`stripe_seen` on the frames) may be skipped or flagged: it is left out of
recall, and a located book over it is no phantom; its count is reported (``unlit``).

These rules forgive two failures: a book merged with its neighbour covers more than half of
each, so both count as found (with the merged edges' errors), and a book split in two
leaves two pieces each inside it, neither a phantom. The strict figures count them:
located and true books are matched one to one, greedily by the intersection over union of
their spans, a match needing more than half (``strict_recall`` = matched / true books,
``strict_precision`` = matched / located books); ``merged`` counts the true books under a
located book that covers more than half of two or more of them, ``split`` the true books
with two or more located books each mostly inside them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.render.scene import ShelfScene
from bookbot_bt.perception.render.shading import RenderOptions
from bookbot_bt.perception.render.shelves import random_shelf, scan_pose
from bookbot_bt.perception.render.truth import BookTruth

Span = tuple[float, float]  # (y_left, y_right), y_left > y_right (m)


def _common(a: Span, b: Span) -> float:
    """The length two spans share (0 when apart)."""
    return max(min(a[0], b[0]) - max(a[1], b[1]), 0.0)


def _overlap(a: Span, b: Span) -> float:
    """The shared length over the narrower span's width."""
    return _common(a, b) / max(min(a[0] - a[1], b[0] - b[1]), 1e-9)


def _iou(a: Span, b: Span) -> float:
    common = _common(a, b)
    return common / max((a[0] - a[1]) + (b[0] - b[1]) - common, 1e-9)


def _within(inner: Span, outer: Span) -> float:
    """The share of ``inner``'s span that lies inside ``outer``."""
    return _common(inner, outer) / max(inner[0] - inner[1], 1e-9)


def match_one_to_one(located: Sequence[Span], true: Sequence[Span]) -> list[tuple[int, int]]:
    """Pairs (located index, true index), each used once, greedily by the spans'
    intersection over union, best first; a pair needs more than half."""
    pairs = sorted(
        ((_iou(a, b), i, j) for i, a in enumerate(located) for j, b in enumerate(true)),
        reverse=True,
    )
    used_a: set[int] = set()
    used_b: set[int] = set()
    out = []
    for iou, i, j in pairs:
        if iou <= 0.5:
            break
        if i in used_a or j in used_b:
            continue
        used_a.add(i)
        used_b.add(j)
        out.append((i, j))
    return out


@dataclass
class Score:
    """Running counts and errors over many frames (m and rad)."""

    truths: int = 0
    found: int = 0
    reported: int = 0
    phantoms: int = 0
    unlit: int = 0
    matched: int = 0
    merged: int = 0
    split: int = 0
    boundary_m: list[float] = field(default_factory=list)
    lean_rad: list[float] = field(default_factory=list)
    thickness_m: list[float] = field(default_factory=list)

    def add(
        self,
        books: Sequence[BookPose],
        truths: Sequence[BookTruth],
        lit: Sequence[bool] | None = None,
    ) -> None:
        """Score one frame's located books against its truth; ``lit`` (per truth) says
        which books the stripe measures (default: all)."""
        seen = [True] * len(truths) if lit is None else list(lit)
        dark = [t for t, ok in zip(truths, seen, strict=True) if not t.partial and not ok]
        whole = [t for t, ok in zip(truths, seen, strict=True) if not t.partial and ok]
        mine = [b for b in books if not b.partial]
        self.truths += len(whole)
        self.unlit += len(dark)
        scored: list[Span] = []
        for book in mine:
            span = (book.y_left, book.y_right)
            if any(_overlap(span, (t.y_left, t.y_right)) > 0.5 for t in dark) and not any(
                _overlap(span, (t.y_left, t.y_right)) > 0.5 for t in whole
            ):
                continue  # over a book the stripe does not measure: not scored
            self.reported += 1
            scored.append(span)
            if not any(_overlap(span, (t.y_left, t.y_right)) > 0.5 for t in whole):
                self.phantoms += 1
        true_spans = [(t.y_left, t.y_right) for t in whole]
        self.matched += len(match_one_to_one(scored, true_spans))
        for span in scored:
            under = sum(_within(t, span) > 0.5 for t in true_spans)
            self.merged += under if under >= 2 else 0
        for t in true_spans:
            self.split += sum(_within(span, t) > 0.5 for span in scored) >= 2
        for truth in whole:
            span = (truth.y_left, truth.y_right)
            best = max(mine, key=lambda b: _overlap((b.y_left, b.y_right), span), default=None)
            if best is None or _overlap((best.y_left, best.y_right), span) <= 0.5:
                continue
            self.found += 1
            if truth.left_visible:
                self.boundary_m.append(abs(best.y_left - truth.y_left))
            if truth.right_visible:
                self.boundary_m.append(abs(best.y_right - truth.y_right))
            self.lean_rad.append(abs(best.lean - truth.lean))
            if truth.left_visible and truth.right_visible:
                self.thickness_m.append(abs(best.thickness - truth.thickness))

    @property
    def recall(self) -> float:
        return self.found / self.truths if self.truths else math.nan

    @property
    def precision(self) -> float:
        return 1.0 - self.phantoms / self.reported if self.reported else math.nan

    @property
    def strict_recall(self) -> float:
        return self.matched / self.truths if self.truths else math.nan

    @property
    def strict_precision(self) -> float:
        return self.matched / self.reported if self.reported else math.nan

    def summary(self) -> dict[str, float]:
        """Recall, precision and the median / 95th percentile errors (mm, deg)."""

        def q(values: list[float], p: float, scale: float) -> float:
            return float(np.percentile(values, p) * scale) if values else math.nan

        return {
            "recall": self.recall,
            "precision": self.precision,
            "books": float(self.truths),
            "unlit": float(self.unlit),
            "strict_recall": self.strict_recall,
            "strict_precision": self.strict_precision,
            "merged": float(self.merged),
            "split": float(self.split),
            "boundary_median_mm": q(self.boundary_m, 50, 1e3),
            "boundary_p95_mm": q(self.boundary_m, 95, 1e3),
            "lean_median_deg": q(self.lean_rad, 50, 180 / math.pi),
            "lean_p95_deg": q(self.lean_rad, 95, 180 / math.pi),
            "thickness_median_mm": q(self.thickness_m, 50, 1e3),
            "thickness_p95_mm": q(self.thickness_m, 95, 1e3),
        }


def bench_scene(
    seed: int, index: int, width_px: int = 512
) -> tuple[ShelfScene, np.ndarray, RenderOptions, np.random.Generator]:
    """The benchmark's scene ``index`` of ``seed``: a shelf, a wavering scan pose, render
    options (noise; a ghost reflection in a third of them) and the rng to render with."""
    rng = np.random.default_rng([seed, index])
    scene = random_shelf(rng)
    T = scan_pose(float(rng.uniform(-0.25, 0.25)), rng=rng)
    ghost = rng.uniform() < 1 / 3
    c0 = int(rng.integers(0, width_px - 120))
    options = RenderOptions(
        noise_sigma=float(rng.uniform(1.0, 3.0)),
        ghost_gain=float(rng.uniform(0.3, 0.5)) if ghost else 0.0,
        ghost_shift_px=int(rng.integers(-25, 25)) or 12,
        ghost_cols=(c0, c0 + 120),
    )
    return scene, T, options, rng


def stripe_seen(
    truths: Sequence[BookTruth], laser: np.ndarray, plain: np.ndarray, *, min_diff: int = 20
) -> list[bool]:
    """Per true book: whether the frames show its stripe (method-independent): over the
    middle half of its spine at the laser line, in at least half of the columns the laser
    frame exceeds the laser-off frame by ``min_diff`` grey levels within 8 rows, and the
    laser-off frame is below saturation (254)."""
    h, w = laser.shape
    out = []
    diff = laser.astype(np.int16) - plain.astype(np.int16)
    for t in truths:
        c0, c1 = sorted((t.col_left, t.col_right))
        cols = np.arange(int(c0 + 0.25 * (c1 - c0)), int(c1 - 0.25 * (c1 - c0)) + 1)
        cols = cols[(cols >= 0) & (cols < w)]
        r = round(t.row)
        if len(cols) == 0 or not 8 <= r < h - 8:
            out.append(False)
            continue
        window = slice(r - 8, r + 9)
        lit = diff[window, cols].max(axis=0) >= min_diff
        burnt = plain[window, cols].max(axis=0) >= 254
        out.append(bool(np.mean(lit & ~burnt) >= 0.5))
    return out


def varied_frames(
    seed: Sequence[int] | int, factors: Sequence[str], sensor: Any
) -> tuple[np.ndarray, np.ndarray, list[BookTruth], list[bool]]:
    """One randomised frame pair with ``factors`` (render.FACTORS) on, drawn from
    ``np.random.default_rng(seed)``: laser and laser-off frames, the truth, and which
    true books the stripe measures (:func:`stripe_seen`)."""
    from bookbot_bt.perception.render import RenderVariation, varied_shelf, varied_view

    rng = np.random.default_rng(seed)
    variation = RenderVariation.sample(rng, factors)
    scene = varied_shelf(rng, factors)
    T = varied_view(rng, scene, factors)
    laser, plain = variation.render(scene, T, sensor, rng)
    truths = variation.ground_truth(scene, T, sensor)
    return laser, plain, truths, stripe_seen(truths, laser, plain)
