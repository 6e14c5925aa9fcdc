"""Books seen on a shelf: views, the camera-to-shelf transform, and merging views.

Perception reports `BookPose` values in the camera frame C of one view (SENSOR.md).
A scan takes several views along a shelf; each book is put in the shelf frame S of its
board (docs/frames.md) and the views are merged into one list, left to right (+y to
-y), in which a book seen in two views is one book.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from bookbot_bt.drivers.interfaces import FloatArray, Pose2D

if TYPE_CHECKING:
    from bookbot_bt.perception.pose import BookPose


@dataclass(frozen=True, eq=False)
class View:
    """Where the camera was when a frame pair was taken.

    Attributes:
        T_world_camera: 4 x 4 pose of the camera frame C in the world frame.
        T_shelf_camera: 4 x 4 pose of C in the board's shelf frame S.
        base: the base's odometry pose at the time.
        q_arm: the arm's joint positions (rad), in the arm driver's order.
        y_m: the shelf position the view was aimed at (S's y).
        stamp_s: clock time of the laser-on frame.
    """

    T_world_camera: FloatArray
    T_shelf_camera: FloatArray
    base: Pose2D
    q_arm: FloatArray
    y_m: float
    stamp_s: float


@dataclass(frozen=True, eq=False)
class ShelfBook:
    """One book on a board, in the board's shelf frame S (metres, radians).

    Attributes:
        y_left_m, y_right_m: S's y of the spine's left and right edges (left > right).
        spine_x_m: S's x of the spine face.
        lean: about S's x axis, positive when the top is toward +y (SENSOR.md sign).
        thickness_m: the book's own thickness.
        partial: never seen whole (an image border cut it in every view).
        seen: in how many views it was found.
        pose: the best observation, in the camera frame of ``view``.
        view: the view of that observation.
        weight: the summed weight of the whole observations ``thickness_m`` is the
            weighted mean of (0: this observation alone; `fuse_observation`).
    """

    y_left_m: float
    y_right_m: float
    spine_x_m: float
    lean: float
    thickness_m: float
    partial: bool
    seen: int
    pose: BookPose
    view: View
    weight: float = 0.0

    @property
    def y_center_m(self) -> float:
        return 0.5 * (self.y_left_m + self.y_right_m)

    @property
    def width_m(self) -> float:
        """Extent along y at the laser line (wider than the thickness when leaning)."""
        return self.y_left_m - self.y_right_m

    def overlap_m(self, other: ShelfBook) -> float:
        """Length of y that both spans share (0 when apart)."""
        return max(0.0, min(self.y_left_m, other.y_left_m) - max(self.y_right_m, other.y_right_m))

    def describe(self) -> str:
        return (
            f"y {self.y_center_m * 1e3:+.0f} mm, {self.thickness_m * 1e3:.1f} mm thick,"
            f" lean {math.degrees(self.lean):+.1f} deg"
        )


def laser_point(
    pose_x_m: float, y_m: float, normal: Sequence[float], offset_m: float
) -> FloatArray:
    """The point of the laser plane ``normal . X = offset_m`` at depth x and lateral y (C)."""
    nx, ny, nz = (float(v) for v in normal)
    z = (offset_m - nx * pose_x_m - ny * y_m) / nz if abs(nz) > 1e-9 else 0.0
    return np.array([pose_x_m, y_m, z, 1.0])


def to_shelf(
    pose: BookPose, view: View, normal: Sequence[float] = (0.0, 0.0, 1.0), offset_m: float = 0.0
) -> ShelfBook:
    """A camera-frame book of ``view`` in the shelf frame (edges taken on the laser plane)."""
    T = view.T_shelf_camera
    left = T @ laser_point(pose.spine_x, pose.y_left, normal, offset_m)
    right = T @ laser_point(pose.spine_x, pose.y_right, normal, offset_m)
    roll = math.atan2(float(T[2, 1]), float(T[1, 1]))
    lean = pose.lean + roll
    y_left, y_right = float(left[1]), float(right[1])
    if y_left < y_right:
        y_left, y_right = y_right, y_left
    return ShelfBook(
        y_left_m=y_left,
        y_right_m=y_right,
        spine_x_m=0.5 * float(left[0] + right[0]),
        lean=lean,
        thickness_m=(y_left - y_right) * math.cos(lean),
        partial=pose.partial,
        seen=1,
        pose=pose,
        view=view,
    )


#: Thickness fusion (`agree`): spans overlapping by this share of the wider one, and
#: thicknesses within AGREE_M plus AGREE_SHARE of the thinner.
AGREE_OVERLAP = 0.7
AGREE_M = 0.004
AGREE_SHARE = 0.1
#: The least weight of one observation in a fused thickness.
MIN_WEIGHT = 0.05


def _centrality(book: ShelfBook) -> float:
    """How far from the view's optical axis the observation was (smaller is better)."""
    return float(abs(book.pose.y_center))


def _better(a: ShelfBook, b: ShelfBook) -> ShelfBook:
    if a.partial != b.partial:
        return b if a.partial else a
    return a if _centrality(a) <= _centrality(b) else b


def same_book(a: ShelfBook, b: ShelfBook, min_overlap: float = 0.5) -> bool:
    """Whether two observations are one book: their spans overlap by at least
    ``min_overlap`` of the narrower one (a partial span counts by its visible part)."""
    narrower = min(a.width_m, b.width_m)
    return narrower > 0.0 and a.overlap_m(b) >= min_overlap * narrower


def inside(part: ShelfBook, book: ShelfBook, min_overlap: float = 0.8) -> bool:
    """Whether ``part`` lies within ``book`` (``min_overlap`` of its own span)."""
    return part.width_m > 0.0 and part.overlap_m(book) >= min_overlap * part.width_m


def merge(books: Sequence[ShelfBook], new: Sequence[ShelfBook]) -> tuple[ShelfBook, ...]:
    """``books`` with the observations of a new view added, left to right.

    A missed boundary (two touching books seen as one) is the likelier error of a view,
    so a split wins: a listed book that holds two or more whole observations of the new
    view is replaced by them, and a new observation that holds two or more listed books
    is dropped for them. Otherwise an observation that is the same book as a listed one
    replaces it when it is better (whole rather than partial, nearer the view's centre);
    either way the book's ``seen`` count grows. Other observations are new books.
    """
    merged = list(books)
    fresh = list(new)
    for book in list(merged):
        parts = [o for o in fresh if not o.partial and inside(o, book)]
        if len(parts) >= 2:
            merged.remove(book)
            merged.extend(replace(part, seen=part.seen + book.seen) for part in parts)
            fresh = [o for o in fresh if o not in parts]
    for observation in fresh:
        held = [book for book in merged if not book.partial and inside(book, observation)]
        if len(held) >= 2:
            for book in held:
                merged[merged.index(book)] = replace(book, seen=book.seen + 1)
            continue
        match = next((i for i, book in enumerate(merged) if same_book(book, observation)), None)
        if match is None:
            merged.append(observation)
            continue
        old = merged[match]
        best = _better(old, observation)
        thickness_m, weight = best.thickness_m, best.weight
        if agree(old, observation):
            thickness_m, weight = fused_thickness(old, observation)
        merged[match] = replace(
            best,
            seen=old.seen + 1,
            partial=old.partial and observation.partial,
            thickness_m=thickness_m,
            weight=weight,
        )
    return tuple(sorted(merged, key=lambda book: -book.y_center_m))


def observation_weight(book: ShelfBook) -> float:
    """How much one whole observation's thickness counts: its weaker boundary's
    confidence (a thickness is as good as its worse edge), at least ``MIN_WEIGHT``."""
    pose = book.pose
    return max(min(pose.confidence_left, pose.confidence_right, 1.0), MIN_WEIGHT)


def agree(a: ShelfBook, b: ShelfBook) -> bool:
    """Whether two whole observations are the same book read alike (their thicknesses
    fused): spans overlapping by ``AGREE_OVERLAP`` of the wider one, thicknesses within
    ``AGREE_M`` (plus ``AGREE_SHARE`` of the thinner). A book seen with a neighbour as one
    in another view is not read alike; its thickness is not averaged with that."""
    if a.partial or b.partial:
        return False
    wider = max(a.width_m, b.width_m)
    slack = AGREE_M + AGREE_SHARE * min(a.thickness_m, b.thickness_m)
    return (
        wider > 0.0
        and a.overlap_m(b) >= AGREE_OVERLAP * wider
        and abs(a.thickness_m - b.thickness_m) <= slack
    )


def fused_thickness(book: ShelfBook, observation: ShelfBook) -> tuple[float, float]:
    """The weighted mean of ``book``'s fused thickness and a new observation's, and the
    summed weight (each view's reading of a spine's edges errs on its own: the mean of
    several is nearer the book's thickness than the best one)."""
    w_old = book.weight if book.weight > 0.0 else observation_weight(book)
    w_new = observation_weight(observation)
    mean = (book.thickness_m * w_old + observation.thickness_m * w_new) / (w_old + w_new)
    return mean, w_old + w_new


def whole(books: Sequence[ShelfBook]) -> tuple[ShelfBook, ...]:
    """The books seen whole at least once, left to right."""
    return tuple(book for book in books if not book.partial)


def shifted(book: ShelfBook, dy_m: float, dx_m: float = 0.0) -> ShelfBook:
    """``book`` moved by ``dy_m`` along the shelf and ``dx_m`` into it, its observation
    kept: the view is moved by the same amount in the shelf frame, so that a plan made
    from the camera-frame pose and the view's camera pose puts the book at the new place."""
    move = np.eye(4)
    move[0, 3], move[1, 3] = dx_m, dy_m
    view = book.view
    T_world_shelf = view.T_world_camera @ np.linalg.inv(view.T_shelf_camera)
    T_shelf_camera = move @ view.T_shelf_camera
    moved = replace(
        view, T_shelf_camera=T_shelf_camera, T_world_camera=T_world_shelf @ T_shelf_camera
    )
    return replace(
        book,
        y_left_m=book.y_left_m + dy_m,
        y_right_m=book.y_right_m + dy_m,
        spine_x_m=book.spine_x_m + dx_m,
        view=moved,
    )


def fused(book: ShelfBook, others: Sequence[ShelfBook]) -> ShelfBook:
    """``book`` at the mean place of its observations (``book`` and ``others``, views of
    the same book taken at other times).

    Each view is taken by the hand camera and placed in the shelf frame with the arm's
    encoders, which do not see the hand's slow wavering: a view taken when the hand was
    displaced by w sees the book displaced by -w. The wavering is a zero-mean oscillation
    of a few seconds' period, so views spread over seconds average it out, where one view
    keeps the displacement of its instant (which a second or two later is as likely of
    the other sign: docs/skills.md, "Where the fingers go")."""
    views = [book, *others]
    dy = float(np.mean([b.y_center_m for b in views])) - book.y_center_m
    dx = float(np.mean([b.spine_x_m for b in views])) - book.spine_x_m
    return shifted(book, dy, dx)
