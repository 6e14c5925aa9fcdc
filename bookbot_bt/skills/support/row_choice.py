"""Choosing the target by the catalogue's row: the best alignment, if it is evidence.

`choose` scores every way the catalogue's target maps onto the books seen
(`bookbot_bt.skills.support.row.candidates`) and takes the best one whose target lies in
the catalogue's window, when three things hold:

- its neighbours are evidence of it (`RowRule.evidence`): what the sides of the
  alignment contribute, the target's own thickness left out, is at most ``-evidence``
  (``-1``: about one neighbour within 1.4 sigma of its listed thickness). A book of the
  catalogue's thickness with nothing around it that fits is not found: it is as likely one
  of the other books of that thickness on the board;
- the whole fit is good (`RowRule.accept`, about -2 a book that fits), or it beats every
  other candidate by `RowRule.clear` and the book measures the catalogue's thickness;
- it beats the best candidate elsewhere (another book) by `RowRule.lead`: two places
  that fit about as well are a coin toss, not a find.

The target is the book seen, or, when the best alignment has it seen as one with a
neighbour, the part of that book of the catalogue's thickness on the target's side
(`resplit`), or the two books seen that the alignment joins.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from bookbot_bt.skills.support.books import ShelfBook, same_book
from bookbot_bt.skills.support.row import Candidate, candidates
from bookbot_bt.skills.support.row_seen import Seen, seen_row


@dataclass(frozen=True)
class RowRule:
    """When a row fit is taken (costs are negative log-likelihood ratios)."""

    accept: float = -2.0
    clear: float = 3.0
    evidence: float = 1.0
    lead: float = 1.0


@dataclass(frozen=True)
class RowChoice:
    """The book the row picked, how well it fits, and against what."""

    book: ShelfBook
    candidate: Candidate
    runner_up: float  # cost of the best candidate elsewhere (inf: none)

    def summary(self) -> str:
        """The fit, its neighbours' share, the best elsewhere, and how the book was read."""
        c = self.candidate
        how = {"left": "; re-split: its left part", "right": "; re-split: its right part"}
        joined = "; two books seen joined" if c.last > c.first else ""
        against = f" against {self.runner_up:.1f}" if math.isfinite(self.runner_up) else ""
        return f"{c.cost:.1f} (neighbours {c.sides:.1f}){against}{how.get(c.part, '')}{joined}"


def resplit(book: ShelfBook, y_left_m: float, y_right_m: float) -> ShelfBook:
    """``book`` with its span changed to [y_right_m, y_left_m] (shelf frame), its
    camera-frame observation moved alike (the same affine map of y), so that a plan made
    from the pose lands on the new span."""
    width = book.y_left_m - book.y_right_m
    pose = book.pose
    scale = (pose.y_left - pose.y_right) / width if width > 0 else 1.0

    def to_camera(y_m: float) -> float:
        return pose.y_right + (y_m - book.y_right_m) * scale

    span = pose.y_right - pose.y_left
    col_scale = (pose.col_right - pose.col_left) / span if span < 0 else 0.0

    def to_column(y_cam: float) -> float:
        return pose.col_left + (y_cam - pose.y_left) * col_scale

    cam_left, cam_right = to_camera(y_left_m), to_camera(y_right_m)
    cut_left, cut_right = y_left_m < book.y_left_m - 1e-6, y_right_m > book.y_right_m + 1e-6
    thickness = (y_left_m - y_right_m) * math.cos(book.lean)
    new_pose = replace(
        pose,
        y_left=cam_left,
        y_right=cam_right,
        thickness=(cam_left - cam_right) * math.cos(pose.lean),
        col_left=to_column(cam_left),
        col_right=to_column(cam_right),
        kind_left="seam" if cut_left else pose.kind_left,
        kind_right="seam" if cut_right else pose.kind_right,
        confidence_left=0.0 if cut_left else pose.confidence_left,
        confidence_right=0.0 if cut_right else pose.confidence_right,
    )
    return replace(
        book, y_left_m=y_left_m, y_right_m=y_right_m, thickness_m=thickness, pose=new_pose
    )


def target_of(
    candidate: Candidate, owners: Sequence[ShelfBook | None], expected_m: float
) -> ShelfBook:
    """The target's book as the candidate maps it."""
    first = owners[candidate.first]
    last = owners[candidate.last]
    if first is None or last is None:
        raise ValueError("a candidate on a hole")
    if candidate.last > candidate.first:
        return resplit(first, first.y_left_m, last.y_right_m)
    if candidate.part == "whole":
        return first
    width = min(expected_m / max(math.cos(first.lean), 0.2), first.width_m)
    if candidate.part == "left":
        return resplit(first, first.y_left_m, first.y_left_m - width)
    return resplit(first, first.y_right_m + width, first.y_right_m)


def choose(
    books: Sequence[ShelfBook],
    row_m: Sequence[float],
    row_index: int,
    expected_m: float,
    allowed: Callable[[ShelfBook], bool],
    matches: Callable[[ShelfBook], bool],
    rule: RowRule = RowRule(),
    window_m: tuple[float, float] | None = None,
) -> RowChoice | str:
    """The target among ``books`` (all seen on the board) by the catalogue's row, or why
    none is taken. ``allowed``: whether a target lies in the catalogue's window (and was
    not rejected); ``matches``: whether it measures the catalogue's thickness;
    ``window_m``: the catalogue's position and how far off it may be (shelf y, m), for the
    holes the target may stand unseen in (None: the target is never taken as unseen)."""
    items, owners = seen_row(books)

    def in_window(item: Seen) -> bool:
        if window_m is None:
            return False
        y_m, off_m = window_m
        return item.y_right_m - off_m <= y_m <= item.y_left_m + off_m

    anchors = [i for i, b in enumerate(owners) if b is not None and allowed(b)]
    holes = [i for i, item in enumerate(items) if item.hole and in_window(item)]
    found = candidates(items, row_m, row_index, anchors=anchors, hidden=holes)
    unseen = [c for c in found if c.part == "hidden"]
    scored = [(c, target_of(c, owners, expected_m)) for c in found if c.part != "hidden"]
    scored = [(c, b) for c, b in scored if allowed(b)]
    if not scored:
        return "no book of the window to align the catalogue's row with"
    scored.sort(key=lambda cb: cb[0].cost)
    best, chosen = scored[0]
    elsewhere = [c.cost for c, b in scored[1:] if not same_book(b, chosen)]
    runner_up = min(elsewhere, default=math.inf)
    hidden = min(unseen, key=lambda c: c.cost, default=None)
    if hidden is not None and hidden.cost < best.cost:
        where = items[hidden.first]
        return (
            "no book fits the catalogue's row (the target fits best unseen, in the"
            f" {where.width_m * 1e3:.0f} mm where no whole book was seen at shelf y"
            f" {where.y_left_m * 1e3:+.0f} to {where.y_right_m * 1e3:+.0f} mm: {hidden.cost:.1f}"
            f" (neighbours {hidden.sides:.1f}), against {best.cost:.1f} for"
            f" {chosen.describe()})"
        )
    if hidden is not None:
        runner_up = min(runner_up, hidden.cost)
    choice = RowChoice(chosen, best, runner_up)
    lead = runner_up - best.cost
    good = best.cost <= rule.accept or (lead >= rule.clear and matches(chosen))
    if best.sides > -rule.evidence:
        why = "its neighbours do not fit the row"
    elif not good:
        why = "the fit is poor"
    elif lead < rule.lead:
        why = "another book fits about as well"
    else:
        return choice
    return (
        f"no book fits the catalogue's row ({why}: best fit {choice.summary()},"
        f" {chosen.describe()})"
    )
