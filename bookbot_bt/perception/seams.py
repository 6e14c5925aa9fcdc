"""Seams between flush neighbours: straight, spine-long lines in the laser-off frame.

Two books standing spine to spine at one depth may show the stripe no gap and no groove
(square spines, a tight row); the camera still sees the seam, a dark straight line along
the books (the crack between the covers, their edges' shading), or a change of cover.
Per spine face, the rectified laser-off image is sampled along lines through every stripe
column at the face's own lean (the image slope of its outer edges: books touching along
their length are parallel), over ``ROWS_UP`` rows above and ``ROWS_DOWN`` below the
stripe (the rows next to it left out). The samples are averaged in ``SEGMENTS``
stretches of rows: a profile across the face per stretch, the paper's differentiation
filter and Hough transform reduced to the one direction that matters.

A seam candidate is a column where a dark line (the profile's valley: the mean of its
neighbours ``WIDTH_PX`` away minus itself, its largest within ``SHIFT_PX`` columns in each
stretch: the edges' slope may be off by a pixel over the rows sampled) stands out of the
face's noise in most stretches, or where the cover changes (a step) in all of them, or a
weaker line runs through every stretch along a change of cover of one sign, or every
stretch shows a line or a step of one sign (two covers of one grey meet at a crack, two
greys at a change): a title, a printed rule or a panel spans part of the height, a seam
all of it. The stripe adds its
own evidence: a dent in depth (a groove of any depth, down to the noise) or a break at
that column. Accepted seams split the face; the seam's column at the stripe gives both
books' edges.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.boundaries import Face
from bookbot_bt.perception.order_stats import clamp, median

FloatArray = NDArray[np.float64]

#: Rows sampled above and below the stripe: a book's lower part (below the laser line,
#: which runs about 90 mm above the board) carries no title on most spines.
ROWS_UP = 60
ROWS_DOWN = 150
SKIP_ROWS = 8
ROW_STEP = 2
SEGMENTS = 6
WIDTH_PX = 2
#: No seam closer than this to a face's end or to another seam (the thinnest book is
#: 6 mm), m.
MIN_SPACING_M = 0.0045
#: A stretch supports a line when its response is this many noise sigmas.
LINE_SIGMAS = 3.5
STEP_SIGMAS = 5.0
DENT_SIGMAS = 3.0
#: A weaker line in every stretch, backed by a change of cover of one sign along it.
WEAK_LINE_SIGMAS = 1.5
WEAK_STEP_SIGMAS = 3.0
WEAK_END_M = 0.007
#: ... or, given the ends' estimated roundings, their radius plus END_MARGIN_M, at least
#: END_FLOOR_M (a book of 6 mm at a face's end keeps its seam).
END_MARGIN_M = 0.0015
END_FLOOR_M = 0.006
MAX_ARC_M = 0.0065
#: A line or a step of one sign in every stretch, at least EITHER_SIGMAS (mean
#: EITHER_MEAN_SIGMAS).
EITHER_SIGMAS = 3.0
EITHER_MEAN_SIGMAS = 4.5
EITHER_BORDER_PX = 12
#: A seam's line may run this many pixels off the face's slope in a stretch.
SHIFT_PX = 1
#: A face whose slope (d col / d row) differs from the row's by more than this is also
#: searched at the row's slope (0.02: 7 px over the 360 rows sampled, about 1 degree).
ROW_SLOPE_DIFF = 0.02


@dataclass(frozen=True)
class Seam:
    """A seam inside face ``face``: its rectified column at the stripe and its y (m);
    the stripe's index where the right book starts; evidence and confidence in [0, 1]."""

    face: int
    col: float
    y_m: float
    split: int
    line_z: float
    dent_z: float
    confidence: float


def _offsets() -> FloatArray:
    """The rows sampled, relative to the stripe's row."""
    out: FloatArray = np.concatenate(
        [
            np.arange(-ROWS_UP, -SKIP_ROWS + 1, ROW_STEP),
            np.arange(SKIP_ROWS, ROWS_DOWN + 1, ROW_STEP),
        ]
    ).astype(np.float64)
    return out


def _profiles(
    rect: NDArray[np.float32],
    row0: int,
    cols: FloatArray,
    rows: FloatArray,
    slope: FloatArray | float,
) -> FloatArray:
    """Mean grey level along lines of ``slope`` (one, or one per column) through (cols,
    rows), per stretch of rows; (SEGMENTS, len(cols)); NaN where a stretch is off the
    image. All faces of a frame go through one call (one remap)."""
    offsets = _offsets().astype(np.float32)
    slopes = np.broadcast_to(np.asarray(slope, np.float64), cols.shape)
    mapx = (cols[None, :] + slopes[None, :] * offsets[:, None]).astype(np.float32)
    mapy = (rows[None, :] + offsets[:, None] - row0).astype(np.float32)
    values = cv2.remap(
        rect, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0
    )
    values = np.where(values < 0, np.nan, values)
    groups = np.array_split(np.arange(len(offsets)), SEGMENTS)
    out = np.full((SEGMENTS, len(cols)), np.nan)
    for k, g in enumerate(groups):
        part = values[g]
        count = np.isfinite(part).sum(axis=0)
        total = np.nansum(part, axis=0)
        out[k] = np.where(count >= len(g) // 2, total / np.maximum(count, 1), np.nan)
    return out


def row_median(values: FloatArray) -> FloatArray:
    """Per row, the median of the finite values (NaN where none)."""
    finite = np.isfinite(values)
    count = finite.sum(axis=1)
    ordered = np.sort(np.where(finite, values, np.inf), axis=1)
    lo = np.take_along_axis(ordered, np.maximum((count - 1) // 2, 0)[:, None], axis=1)[:, 0]
    hi = np.take_along_axis(ordered, np.maximum(count // 2, 0)[:, None], axis=1)[:, 0]
    out: FloatArray = np.where(count > 0, 0.5 * (lo + hi), np.nan)
    return out


def _robust_sigma(values: FloatArray, floor: float) -> FloatArray:
    """Per row, 1.4826 times the median absolute deviation (NaN ignored), at least floor."""
    mad = row_median(np.abs(values - row_median(values)[:, None]))
    out: FloatArray = np.maximum(1.4826 * np.nan_to_num(mad, nan=floor), floor)
    return out


def _stacked(blocks: list[FloatArray]) -> FloatArray:
    """The rows of equally tall blocks one after another, each row padded with NaN to
    the widest block's width."""
    width = max(b.shape[1] for b in blocks)
    out = np.full((sum(b.shape[0] for b in blocks), width), np.nan)
    row = 0
    for b in blocks:
        out[row : row + b.shape[0], : b.shape[1]] = b
        row += b.shape[0]
    return out


def _dents(points: FloatArray, face: Face, y_seam: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Per candidate y: the stripe's dent (m, how far its points within 1.2 mm lie behind
    the face's line beyond those 2 to 5 mm away) in noise sigmas, and whether the stripe
    breaks there (no point within 0.8 mm)."""
    y = points[face.start : face.stop, 1]
    resid = points[face.start : face.stop, 0] - (face.x0_m + face.slope * (y - face.y_mid_m))
    sigma = max(1.4826 * float(median(np.abs(resid - median(resid)))), 2e-5)
    dz = np.zeros(len(y_seam))
    gap = np.zeros(len(y_seam), bool)
    for k, ys in enumerate(y_seam):
        d = np.abs(y - ys)
        near = d < 0.0012
        ring = (d > 0.002) & (d < 0.005)
        if not near.any():
            gap[k] = True
            continue
        base = float(median(resid[ring])) if ring.any() else 0.0
        dz[k] = (float(resid[near].max()) - base) / sigma
        gap[k] = not (d < 0.0008).any()
    return dz, gap


@dataclass(frozen=True)
class FaceEvidence:
    """The seam evidence across one face, per candidate column ``centre`` (rectified):
    its y on the stripe, the valley's and the step's responses per stretch in noise
    sigmas (SEGMENTS, n; NaN off the image; ``z_v`` the largest within SHIFT_PX columns,
    ``z_raw`` on the column itself), how many stretches are on the image, and
    the stripe's dent (noise sigmas) and break there (only where the image asks)."""

    face: int
    centre: FloatArray
    y: FloatArray
    pc: FloatArray
    py: FloatArray
    z_v: FloatArray
    z_raw: FloatArray
    z_s: FloatArray
    on: NDArray[np.intp]
    dent_z: FloatArray
    broken: NDArray[np.bool_]


def _shift_max(z: FloatArray, reach: int) -> FloatArray:
    """Per stretch, the largest response within ``reach`` columns: a seam's line may run
    a pixel off the face's slope over the 210 rows sampled (the edges' slope error)."""
    out = z.copy()
    finite = np.where(np.isfinite(z), z, -np.inf)
    for k in range(1, reach + 1):
        out[:, k:] = np.fmax(out[:, k:], finite[:, :-k])
        out[:, :-k] = np.fmax(out[:, :-k], finite[:, k:])
    return np.where(np.isfinite(z), out, np.nan)


def face_evidence(
    rect: NDArray[np.float32],
    row0: int,
    points: FloatArray,
    pixels: FloatArray,
    faces: list[Face],
    slopes: FloatArray,
    fx: float,
    only: NDArray[np.bool_] | None = None,
) -> list[FaceEvidence]:
    """The seam evidence inside every face (see :func:`find_seams`), or only inside the
    faces marked in ``only``."""
    out: list[FaceEvidence] = []
    todo: list[tuple[int, FloatArray, FloatArray, FloatArray, FloatArray]] = []
    for i, face in enumerate(faces):
        if only is not None and not only[i]:
            continue
        pc = pixels[face.start : face.stop, 0]
        pr = pixels[face.start : face.stop, 1]
        py = points[face.start : face.stop, 1]
        if len(pc) < 8:
            continue
        order = np.argsort(pc)
        pc, pr, py = pc[order], pr[order], py[order]
        depth = float(median(points[face.start : face.stop, 0]))
        margin_px = MIN_SPACING_M * fx / depth
        c0, c1 = pc[0] + margin_px, pc[-1] - margin_px
        if c1 - c0 < 1:
            continue
        cols = np.arange(math.floor(c0) - WIDTH_PX, math.ceil(c1) + WIDTH_PX + 1, dtype=np.float64)
        todo.append((i, pc, pr, py, cols))
    if not todo:
        return out
    # every face's lines in one remap
    all_cols = np.concatenate([t[4] for t in todo])
    all_rows = np.concatenate([np.interp(t[4], t[1], t[2]) for t in todo])
    all_slopes = np.concatenate([np.full(len(t[4]), float(slopes[t[0]])) for t in todo])
    profiles = _profiles(rect, row0, all_cols, all_rows, all_slopes)
    bounds = np.cumsum([0] + [len(t[4]) for t in todo])
    w = WIDTH_PX
    profs = [profiles[:, a:b] for a, b in itertools.pairwise(bounds)]
    valleys = [0.5 * (p[:, : -2 * w] + p[:, 2 * w :]) - p[:, w:-w] for p in profs]
    steps_all = [p[:, 2 * w :] - p[:, : -2 * w] for p in profs]
    # every face's stretches' noise in one batch (rows padded with NaN, which is ignored)
    sigma_v = _robust_sigma(_stacked(valleys), 0.4).reshape(len(todo), SEGMENTS)
    sigma_s = _robust_sigma(_stacked(steps_all), 0.6).reshape(len(todo), SEGMENTS)
    for t, ((i, pc, _, py, cols), prof) in enumerate(zip(todo, profs, strict=True)):
        centre = cols[w:-w]
        z_raw = valleys[t] / sigma_v[t][:, None]
        z_v = _shift_max(z_raw, SHIFT_PX)
        z_s = steps_all[t] / sigma_s[t][:, None]
        on = np.isfinite(prof[:, w:-w]).sum(axis=0)
        y_c = np.interp(centre, pc, py)
        lines = (z_v >= LINE_SIGMAS).sum(axis=0)
        steps = ((z_s >= STEP_SIGMAS).sum(axis=0) == on) | ((z_s <= -STEP_SIGMAS).sum(axis=0) == on)
        dent_z = np.zeros(len(centre))
        broken = np.zeros(len(centre), bool)
        maybe = np.nonzero((on >= 4) & ((lines >= on - 1) | steps))[0]
        if len(maybe):
            dent_z[maybe], broken[maybe] = _dents(points, faces[i], y_c[maybe])
        out.append(FaceEvidence(i, centre, y_c, pc, py, z_v, z_raw, z_s, on, dent_z, broken))
    return out


def _decide(
    ev: FaceEvidence,
    face: Face,
    points: FloatArray,
    width_px: int = 0,
    end_m: tuple[float, float] = (WEAK_END_M, WEAK_END_M),
) -> tuple[FloatArray, ...]:
    """Per candidate of one face: the evidence of an accepted seam (0 where none), the
    line's score (placement), and its weakest and median stretch (noise sigmas)."""
    z_v, z_s, on, dent_z, broken = ev.z_v, ev.z_s, ev.on, ev.dent_z, ev.broken
    finite_v, finite_s = np.isfinite(z_v), np.isfinite(z_s)
    lines = (z_v >= LINE_SIGMAS).sum(axis=0)
    # placed by the line's own columns (the shifted maxima are flat over 2 SHIFT_PX)
    score = np.nansum(clamp(ev.z_raw, -2.0, 8.0), axis=0)
    zmin = np.min(np.where(finite_v, z_v, np.inf), axis=0)
    zmed = median(np.where(finite_v, z_v, -np.inf), axis=0)
    steps = ((z_s >= STEP_SIGMAS).sum(axis=0) == on) | ((z_s <= -STEP_SIGMAS).sum(axis=0) == on)
    step_score = np.min(np.where(finite_s, np.abs(z_s), np.inf), axis=0)
    step_score = np.where(np.isfinite(step_score), step_score, 0.0)
    # a seam spans every stretch; a title, a rule or a panel only some of them
    strong = (on >= 4) & (lines == on)
    backed = (on >= 4) & (lines >= on - 1) & (zmed >= 2 * LINE_SIGMAS)
    backed &= (dent_z >= DENT_SIGMAS + 2) | broken
    stepped = (on >= 4) & steps & ((dent_z >= DENT_SIGMAS) | (step_score >= 2 * STEP_SIGMAS))
    # or a weaker line in every stretch along a change of cover of one sign (a pattern's
    # edges change sign, a letter's stroke is a line without a step) ...
    one_sign = ((z_s > 0) | ~finite_s).all(axis=0) | ((z_s < 0) | ~finite_s).all(axis=0)
    mean_v = np.nansum(z_v, axis=0) / np.maximum(finite_v.sum(axis=0), 1)
    step_med = median(np.where(finite_s, np.abs(z_s), -np.inf), axis=0)
    weak = (on >= SEGMENTS - 1) & (zmin >= WEAK_LINE_SIGMAS) & (mean_v >= LINE_SIGMAS)
    weak &= one_sign & (step_med >= WEAK_STEP_SIGMAS)
    # ... clear of the face's ends by more than a rounded edge's arc: where the arc
    # begins, the cover's shading turns along the whole spine as at a seam
    y_first, y_last = points[face.start, 1], points[face.stop - 1, 1]
    weak &= (y_first - ev.y >= end_m[0]) & (ev.y - y_last >= end_m[1])
    # or, in every stretch, a line or a step of the side's one sign (a seam between two
    # covers of one colour shows its crack; between two colours, a change), clear of the
    # face's ends as above: a title, a rule or a pattern's edge does not span every
    # stretch of the height with one sign
    step_part = np.where(finite_s, np.abs(z_s), np.nan) * np.where(one_sign, 1.0, 0.0)[None, :]
    either = np.fmax(np.where(finite_v, z_v, np.nan), step_part)
    e_min = np.min(np.where(np.isfinite(either), either, np.inf), axis=0)
    e_mean = np.nansum(either, axis=0) / np.maximum(np.isfinite(either).sum(axis=0), 1)
    both = (on == SEGMENTS) & (e_min >= EITHER_SIGMAS) & (e_mean >= EITHER_MEAN_SIGMAS)
    both &= (y_first - ev.y >= end_m[0]) & (ev.y - y_last >= end_m[1])
    if width_px:  # the frame's own border is a step in every stretch
        both &= (ev.centre >= EITHER_BORDER_PX) & (ev.centre <= width_px - 1 - EITHER_BORDER_PX)
    accepted = strong | backed | stepped | weak | both
    evidence = np.where(accepted, score + step_score + 2.0 * dent_z, 0.0)
    return evidence, score, zmin, zmed


def end_reach(radii: tuple[FloatArray, FloatArray], face: int) -> tuple[float, float]:
    """How far from face ``face``'s left and right stripe ends its weaker seam rules stay
    (m): past the rounded edge's arc, whose beginning turns the cover's shading along the
    whole spine as a seam does: the end's estimated radius (``radii``: left and right per
    face) plus END_MARGIN_M, at least END_FLOOR_M (an arc the stripe does not show),
    at most WEAK_END_M."""
    out = []
    for side in radii:
        r = float(side[face]) if np.isfinite(side[face]) else MAX_ARC_M
        out.append(min(max(r + END_MARGIN_M, END_FLOOR_M), WEAK_END_M))
    return out[0], out[1]


def find_seams(
    rect: NDArray[np.float32],
    row0: int,
    points: FloatArray,
    pixels: FloatArray,
    faces: list[Face],
    slopes: FloatArray,
    fx: float,
    row_slope: float | None = None,
    radii: tuple[FloatArray, FloatArray] | None = None,
) -> list[Seam]:
    """The seams inside the faces, given the rectified laser-off band ``rect`` (its first
    row is image row ``row0``), the stripe's points and rectified pixels (sorted along y),
    and each face's image slope d col / d row.

    ``row_slope``, the slope of the row's books (the median over the frame's faces), is
    tried too inside every face whose own slope differs from it by more than
    ROW_SLOPE_DIFF: a face that merges flush neighbours gets its slope from its outer
    edges, which may be two books' edges or none (a dark cover beside a dark gap), while
    the seams inside run parallel to the row's books; a seam's line sampled off its own
    slope smears across the stretches. Per column, the slope with the larger evidence
    counts."""
    out: list[Seam] = []
    evidences = face_evidence(rect, row0, points, pixels, faces, slopes, fx)
    alt: dict[int, FaceEvidence] = {}
    if row_slope is not None and len(faces):
        differ = np.abs(np.asarray(slopes, np.float64) - row_slope) > ROW_SLOPE_DIFF
        if differ.any():
            alt_slopes = np.where(differ, row_slope, slopes)
            for ev in face_evidence(rect, row0, points, pixels, faces, alt_slopes, fx, differ):
                alt[ev.face] = ev
    for ev in evidences:
        face = faces[ev.face]
        ends = (WEAK_END_M, WEAK_END_M) if radii is None else end_reach(radii, ev.face)
        evidence, score, zmin, zmed = _decide(ev, face, points, rect.shape[1], ends)
        scores = [score]  # per column, the slope its evidence came from places it
        source = np.zeros(len(evidence), np.intp)
        if ev.face in alt:
            evidence2, score2, zmin2, zmed2 = _decide(
                alt[ev.face], face, points, rect.shape[1], ends
            )
            better = evidence2 > evidence
            evidence = np.where(better, evidence2, evidence)
            zmin = np.where(better, zmin2, zmin)
            zmed = np.where(better, zmed2, zmed)
            scores.append(score2)
            source[better] = 1
        centre, y_c = ev.centre, ev.y
        chosen: list[int] = []
        for k in np.argsort(-evidence):
            if evidence[k] <= 0:
                break
            if any(abs(y_c[k] - y_c[j]) < MIN_SPACING_M for j in chosen):
                continue
            chosen.append(int(k))
        for k in sorted(chosen, key=lambda j: centre[j]):
            col = float(centre[k])
            if 0 < k < len(centre) - 1:  # sub-pixel: the response's parabola vertex
                placed = scores[source[k]]
                a, b, c = placed[k - 1], placed[k], placed[k + 1]
                den = a - 2 * b + c
                if den < 0:
                    col += float(clamp(0.5 * (a - c) / den, -0.5, 0.5))
            y_seam = float(np.interp(col, ev.pc, ev.py))
            split = face.start + int(np.searchsorted(-points[face.start : face.stop, 1], -y_seam))
            confidence = float(1.0 - math.exp(-evidence[k] / 20.0))
            line_z, med_z = float(zmin[k]), float(zmed[k])
            out.append(Seam(ev.face, col, y_seam, split, line_z, med_z, confidence))
    return out
