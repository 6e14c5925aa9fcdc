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
#: The decision's limits in the order its kernel reads them.
LIMITS = np.array(
    [
        LINE_SIGMAS,
        STEP_SIGMAS,
        DENT_SIGMAS,
        WEAK_LINE_SIGMAS,
        WEAK_STEP_SIGMAS,
        EITHER_SIGMAS,
        EITHER_MEAN_SIGMAS,
        WEAK_END_M,
        EITHER_BORDER_PX,
        SEGMENTS,
    ],
    np.float64,
)
#: The least noise sigma of a stretch's valleys and steps (grey levels).
VALLEY_FLOOR = 0.4
STEP_FLOOR = 0.6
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


#: The rows sampled (float32, as the remap's maps are built from them).
OFFSETS = _offsets().astype(np.float32)
#: The first row of each stretch among the rows sampled (``np.array_split``'s groups).
GROUPS = np.cumsum(
    [0] + [len(g) for g in np.array_split(np.arange(len(_offsets())), SEGMENTS)]
).astype(np.int64)


def samples(
    rect: NDArray[np.float32],
    row0: int,
    cols: FloatArray,
    rows: FloatArray,
    slope: FloatArray | float,
) -> NDArray[np.float32]:
    """The grey level along lines of ``slope`` (one, or one per column) through (cols,
    rows) at each row sampled (rows sampled, len(cols)); negative off the image. All faces
    of a frame go through one call (one remap)."""
    from bookbot_bt.perception.kernels.seams import maps_kernel

    slopes = np.asarray(slope, np.float64)
    if slopes.shape != cols.shape:
        slopes = np.broadcast_to(slopes, cols.shape)
    mapx, mapy = maps_kernel(
        np.ascontiguousarray(cols, np.float64),
        np.ascontiguousarray(rows, np.float64),
        np.ascontiguousarray(slopes),
        OFFSETS,
        int(row0),
    )
    values = cv2.remap(
        rect, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0
    )
    out: NDArray[np.float32] = np.asarray(values, np.float32)
    return out


def dents(points: FloatArray, face: Face, y_seam: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Per candidate y: the stripe's dent (m, how far its points within 1.2 mm lie behind
    the face's line beyond the median of those 2 to 5 mm away) in noise sigmas (the robust
    sigma of the points' residuals to the face's line, at least 20 um), and whether the
    stripe breaks there (no point within 0.8 mm). One compiled pass
    (:func:`bookbot_bt.perception.kernels.seams.dents_kernel`)."""
    from bookbot_bt.perception.kernels.seams import dents_kernel

    out: tuple[FloatArray, FloatArray] = dents_kernel(
        np.ascontiguousarray(points[face.start : face.stop, 0]),
        np.ascontiguousarray(points[face.start : face.stop, 1]),
        float(face.x0_m),
        float(face.slope),
        float(face.y_mid_m),
        np.ascontiguousarray(y_seam, np.float64),
        0.0012,
        0.002,
        0.005,
        0.0008,
        2e-5,
    )
    return out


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


_Prepared = tuple[FloatArray, FloatArray, FloatArray, FloatArray]


def _prepare(points: FloatArray, pixels: FloatArray, face: Face, fx: float) -> _Prepared | None:
    """A face's stripe columns, rows and y in column order, and the columns sampled
    across it (None when the face is too narrow to hold a seam)."""
    pc = pixels[face.start : face.stop, 0]
    pr = pixels[face.start : face.stop, 1]
    py = points[face.start : face.stop, 1]
    if len(pc) < 8:
        return None
    order = np.argsort(pc)
    pc, pr, py = pc[order], pr[order], py[order]
    depth = float(median(points[face.start : face.stop, 0]))
    margin_px = MIN_SPACING_M * fx / depth
    c0, c1 = pc[0] + margin_px, pc[-1] - margin_px
    if c1 - c0 < 1:
        return None
    cols = np.arange(math.floor(c0) - WIDTH_PX, math.ceil(c1) + WIDTH_PX + 1, dtype=np.float64)
    return pc, pr, py, cols


def face_evidence(
    rect: NDArray[np.float32],
    row0: int,
    points: FloatArray,
    pixels: FloatArray,
    faces: list[Face],
    slopes: FloatArray,
    fx: float,
    only: NDArray[np.bool_] | None = None,
    prepared: dict[int, _Prepared | None] | None = None,
) -> list[FaceEvidence]:
    """The seam evidence inside every face (see :func:`find_seams`), or only inside the
    faces marked in ``only``. ``prepared`` keeps each face's columns sampled (they do not
    depend on the slope) for a second call on the same faces."""
    out: list[FaceEvidence] = []
    todo: list[tuple[int, FloatArray, FloatArray, FloatArray, FloatArray]] = []
    prepared = {} if prepared is None else prepared
    for i, face in enumerate(faces):
        if only is not None and not only[i]:
            continue
        if i not in prepared:
            prepared[i] = _prepare(points, pixels, face, fx)
        ready = prepared[i]
        if ready is not None:
            todo.append((i, *ready))
    if not todo:
        return out

    # every face's lines in one remap, their evidence in one compiled pass
    from bookbot_bt.perception.kernels.seams import evidence_kernel

    all_cols = np.concatenate([t[4] for t in todo])
    all_rows = np.concatenate([np.interp(t[4], t[1], t[2]) for t in todo])
    all_slopes = np.concatenate([np.full(len(t[4]), float(slopes[t[0]])) for t in todo])
    values = samples(rect, row0, all_cols, all_rows, all_slopes)
    bounds = np.cumsum([0] + [len(t[4]) for t in todo]).astype(np.int64)
    z_v_all, z_raw_all, z_s_all, on_all, maybe_all = evidence_kernel(
        values,
        GROUPS,
        bounds,
        WIDTH_PX,
        SHIFT_PX,
        VALLEY_FLOOR,
        STEP_FLOOR,
        LINE_SIGMAS,
        STEP_SIGMAS,
    )
    w = WIDTH_PX
    for t, (i, pc, _, py, cols) in enumerate(todo):
        a, b = int(bounds[t]) - 2 * w * t, int(bounds[t + 1]) - 2 * w * (t + 1)
        centre = cols[w:-w]
        y_c = np.interp(centre, pc, py)
        dent_z = np.zeros(len(centre))
        broken = np.zeros(len(centre), bool)
        maybe = np.nonzero(maybe_all[a:b])[0]
        if len(maybe):
            dent_z[maybe], broken[maybe] = dents(points, faces[i], y_c[maybe])
        z_v, z_raw, z_s = z_v_all[:, a:b], z_raw_all[:, a:b], z_s_all[:, a:b]
        on = on_all[a:b]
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
    line's score (placement), and its weakest and median stretch (noise sigmas).

    A candidate is accepted when a line stands out in every stretch on the image (a seam
    spans every stretch; a title, a rule or a panel only some of them), or in all but one
    with the stripe's dent (DENT_SIGMAS + 2) or break there and a median stretch of
    2 LINE_SIGMAS, or a step of one sign in every stretch backed by the stripe's dent or
    twice as strong; or a weaker line (WEAK_LINE_SIGMAS, LINE_SIGMAS on average) in every
    stretch along a change of cover of one sign (median WEAK_STEP_SIGMAS: a pattern's edges
    change sign, a letter's stroke is a line without a step); or, in every stretch, a line
    or a step of the one sign (EITHER_SIGMAS, EITHER_MEAN_SIGMAS on average: a seam between
    two covers of one colour shows its crack, between two colours a change), away from the
    frame's border. The last two kinds only ``end_m`` (left, right; default WEAK_END_M)
    or more from the face's ends (where a rounded edge's arc begins, the cover's shading
    turns along the whole spine as at a seam). The score places a line by its own columns
    (the shifted maxima are flat over 2 SHIFT_PX); the evidence adds the weakest step and
    twice the dent. One compiled pass
    (:func:`bookbot_bt.perception.kernels.seams.decide_kernel`)."""
    from bookbot_bt.perception.kernels.seams import decide_kernel

    out: tuple[FloatArray, ...] = decide_kernel(
        ev.z_v,
        ev.z_raw,
        ev.z_s,
        ev.on,
        ev.dent_z,
        ev.broken,
        ev.y,
        ev.centre,
        float(points[face.start, 1]),
        float(points[face.stop - 1, 1]),
        float(end_m[0]),
        float(end_m[1]),
        int(width_px),
        LIMITS,
    )
    return out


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
    prepared: dict[int, _Prepared | None] = {}
    evidences = face_evidence(rect, row0, points, pixels, faces, slopes, fx, prepared=prepared)
    alt: dict[int, FaceEvidence] = {}
    if row_slope is not None and len(faces):
        differ = np.abs(np.asarray(slopes, np.float64) - row_slope) > ROW_SLOPE_DIFF
        if differ.any():
            alt_slopes = np.where(differ, row_slope, slopes)
            for ev in face_evidence(
                rect, row0, points, pixels, faces, alt_slopes, fx, differ, prepared
            ):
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
        centre = ev.centre
        # the candidates strongest first, as Python floats (the same differences)
        strength, y_c = evidence.tolist(), ev.y.tolist()
        chosen: list[int] = []
        for k in np.argsort(-evidence).tolist():
            if strength[k] <= 0:
                break
            if any(abs(y_c[k] - y_c[j]) < MIN_SPACING_M for j in chosen):
                continue
            chosen.append(k)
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
