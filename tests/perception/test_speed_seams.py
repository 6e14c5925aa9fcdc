"""The seams' evidence and decision in their compiled form give the same values, bit for bit,
as their numpy forms (kept here as references).

Inputs are rendered shelves of every variation factor (seeds no benchmark uses), with
seams' lines and changes of cover painted in where the rules need them.
"""

from __future__ import annotations

import itertools
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.boundaries import Face
from bookbot_bt.perception.locate import analyse
from bookbot_bt.perception.seams import (
    DENT_SIGMAS,
    EITHER_BORDER_PX,
    EITHER_MEAN_SIGMAS,
    EITHER_SIGMAS,
    LINE_SIGMAS,
    MIN_SPACING_M,
    OFFSETS,
    SEGMENTS,
    SHIFT_PX,
    STEP_FLOOR,
    STEP_SIGMAS,
    VALLEY_FLOOR,
    WEAK_END_M,
    WEAK_LINE_SIGMAS,
    WEAK_STEP_SIGMAS,
    WIDTH_PX,
    _decide,
    face_evidence,
)
from tests.perception.speed_refs import FramePairs, row_median

FloatArray = NDArray[np.float64]


# ------------------------------------------------------------------ the seams' evidence
def _ref_samples(
    rect: NDArray[np.float32], row0: int, cols: FloatArray, rows: FloatArray, slopes: FloatArray
) -> Any:
    """The grey levels along the lines sampled (the maps built by numpy)."""
    offsets = OFFSETS.astype(np.float32)
    mapx = (cols[None, :] + slopes[None, :] * offsets[:, None]).astype(np.float32)
    mapy = (rows[None, :] + offsets[:, None] - row0).astype(np.float32)
    return cv2.remap(
        rect, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0
    )


def _ref_profiles(values: NDArray[np.float32]) -> FloatArray:
    """The stretches' mean grey levels of the remapped lines (NaN off the image)."""
    values = np.where(values < 0, np.nan, values)
    groups = np.array_split(np.arange(values.shape[0]), SEGMENTS)
    out = np.full((SEGMENTS, values.shape[1]), np.nan)
    for k, g in enumerate(groups):
        part = values[g]
        count = np.isfinite(part).sum(axis=0)
        total = np.nansum(part, axis=0)
        out[k] = np.where(count >= len(g) // 2, total / np.maximum(count, 1), np.nan)
    return out


def _ref_robust_sigma(values: FloatArray, floor: float) -> FloatArray:
    mad = row_median(np.abs(values - row_median(values)[:, None]))
    out: FloatArray = np.maximum(1.4826 * np.nan_to_num(mad, nan=floor), floor)
    return out


def _ref_stacked(blocks: list[FloatArray]) -> FloatArray:
    width = max(b.shape[1] for b in blocks)
    out = np.full((sum(b.shape[0] for b in blocks), width), np.nan)
    row = 0
    for b in blocks:
        out[row : row + b.shape[0], : b.shape[1]] = b
        row += b.shape[0]
    return out


def _ref_shift_max(z: FloatArray, reach: int) -> FloatArray:
    out = z.copy()
    finite = np.where(np.isfinite(z), z, -np.inf)
    for k in range(1, reach + 1):
        out[:, k:] = np.fmax(out[:, k:], finite[:, :-k])
        out[:, :-k] = np.fmax(out[:, :-k], finite[:, k:])
    return np.where(np.isfinite(z), out, np.nan)


def _ref_dents(points: FloatArray, face: Face, y_seam: FloatArray) -> tuple[FloatArray, Any]:
    y = points[face.start : face.stop, 1]
    resid = points[face.start : face.stop, 0] - (face.x0_m + face.slope * (y - face.y_mid_m))
    sigma = max(1.4826 * float(np.median(np.abs(resid - np.median(resid)))), 2e-5)
    dz = np.zeros(len(y_seam))
    gap = np.zeros(len(y_seam), bool)
    for k, ys in enumerate(y_seam):
        d = np.abs(y - ys)
        near = d < 0.0012
        ring = (d > 0.002) & (d < 0.005)
        if not near.any():
            gap[k] = True
            continue
        base = float(np.median(resid[ring])) if ring.any() else 0.0
        dz[k] = (float(resid[near].max()) - base) / sigma
        gap[k] = not (d < 0.0008).any()
    return dz, gap


def reference_evidence(
    rect: NDArray[np.float32],
    row0: int,
    points: FloatArray,
    pixels: FloatArray,
    faces: list[Face],
    slopes: FloatArray,
    fx: float,
) -> list[tuple[Any, ...]]:
    """The seams' evidence per face in its direct form: (face, centre, y, z_v, z_raw,
    z_s, on, dent_z, broken)."""
    todo = []
    for i, face in enumerate(faces):
        pc = pixels[face.start : face.stop, 0]
        pr = pixels[face.start : face.stop, 1]
        py = points[face.start : face.stop, 1]
        if len(pc) < 8:
            continue
        order = np.argsort(pc)
        pc, pr, py = pc[order], pr[order], py[order]
        depth = float(np.median(points[face.start : face.stop, 0]))
        margin_px = MIN_SPACING_M * fx / depth
        c0, c1 = pc[0] + margin_px, pc[-1] - margin_px
        if c1 - c0 < 1:
            continue
        cols = np.arange(
            int(np.floor(c0)) - WIDTH_PX, int(np.ceil(c1)) + WIDTH_PX + 1, dtype=np.float64
        )
        todo.append((i, pc, pr, py, cols))
    if not todo:
        return []
    all_cols = np.concatenate([t[4] for t in todo])
    all_rows = np.concatenate([np.interp(t[4], t[1], t[2]) for t in todo])
    all_slopes = np.concatenate([np.full(len(t[4]), float(slopes[t[0]])) for t in todo])
    profiles = _ref_profiles(_ref_samples(rect, row0, all_cols, all_rows, all_slopes))
    bounds = np.cumsum([0] + [len(t[4]) for t in todo])
    w = WIDTH_PX
    profs = [profiles[:, a:b] for a, b in itertools.pairwise(bounds)]
    valleys = [0.5 * (p[:, : -2 * w] + p[:, 2 * w :]) - p[:, w:-w] for p in profs]
    steps_all = [p[:, 2 * w :] - p[:, : -2 * w] for p in profs]
    sigma_v = _ref_robust_sigma(_ref_stacked(valleys), VALLEY_FLOOR).reshape(len(todo), -1)
    sigma_s = _ref_robust_sigma(_ref_stacked(steps_all), STEP_FLOOR).reshape(len(todo), -1)
    out = []
    for t, ((i, pc, _, py, cols), prof) in enumerate(zip(todo, profs, strict=True)):
        centre = cols[w:-w]
        z_raw = valleys[t] / sigma_v[t][:, None]
        z_v = _ref_shift_max(z_raw, SHIFT_PX)
        z_s = steps_all[t] / sigma_s[t][:, None]
        on = np.isfinite(prof[:, w:-w]).sum(axis=0)
        y_c = np.interp(centre, pc, py)
        lines = (z_v >= LINE_SIGMAS).sum(axis=0)
        steps = ((z_s >= STEP_SIGMAS).sum(axis=0) == on) | ((z_s <= -STEP_SIGMAS).sum(axis=0) == on)
        dent_z = np.zeros(len(centre))
        broken = np.zeros(len(centre), bool)
        maybe = np.nonzero((on >= 4) & ((lines >= on - 1) | steps))[0]
        if len(maybe):
            dent_z[maybe], broken[maybe] = _ref_dents(points, faces[i], y_c[maybe])
        out.append((i, centre, y_c, z_v, z_raw, z_s, on, dent_z, broken))
    return out


def test_the_seams_evidence_equals_its_direct_form(
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(12)
    asked = 0
    for laser, plain in varied_frame_pairs:
        result = analyse(laser, sensor, plain)
        faces = list(result.faces)
        assert faces
        rect = sensor.undistort(plain).astype(np.float32)
        rect[~sensor.rectified_valid()] = np.nan
        slopes = rng.uniform(-0.4, 0.4, len(faces))
        slopes[::2] = 0.0
        for face, slope in zip(faces, slopes, strict=True):
            # a seam's dark line down the middle of every face, at the face's slope
            col, row = result.pixels[(face.start + face.stop) // 2]
            for r in range(sensor.height):
                c = round(col + slope * (r - row))
                if 0 <= c < sensor.width:
                    rect[r, c] *= np.float32(0.5)
        # the whole frame, and a band cut close to the stripe (lines run off it)
        rows = result.pixels[:, 1]
        row0 = max(int(rows.min()) - 30, 0)
        for band, start in ((rect, 0), (rect[row0 : int(rows.max()) + 60], row0)):
            args = (band, start, result.points, result.pixels, faces, slopes, sensor.fx)
            got = face_evidence(*args)
            want = reference_evidence(*args)
            assert len(got) == len(want) > 0
            for ev, ref in zip(got, want, strict=True):
                assert ev.face == ref[0]
                fields = (ev.centre, ev.y, ev.z_v, ev.z_raw, ev.z_s, ev.on, ev.dent_z, ev.broken)
                for a, b in zip(fields, ref[1:], strict=True):
                    assert np.array_equal(a, b, equal_nan=True)
                asked += int(np.count_nonzero(ref[7])) + int(np.count_nonzero(ref[8]))
    assert asked >= 5  # the stripe's dents were measured somewhere


def reference_decide(
    ev: Any,
    face: Face,
    points: FloatArray,
    width_px: int = 0,
    end_m: tuple[float, float] = (WEAK_END_M, WEAK_END_M),
) -> tuple[FloatArray, ...]:
    """The seams' decision per candidate of one face in its numpy form."""
    z_v, z_s, on, dent_z, broken = ev.z_v, ev.z_s, ev.on, ev.dent_z, ev.broken
    finite_v, finite_s = np.isfinite(z_v), np.isfinite(z_s)
    lines = (z_v >= LINE_SIGMAS).sum(axis=0)
    # placed by the line's own columns (the shifted maxima are flat over 2 SHIFT_PX)
    score = np.nansum(np.clip(ev.z_raw, -2.0, 8.0), axis=0)
    zmin = np.min(np.where(finite_v, z_v, np.inf), axis=0)
    zmed = np.median(np.where(finite_v, z_v, -np.inf), axis=0)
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
    step_med = np.median(np.where(finite_s, np.abs(z_s), -np.inf), axis=0)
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


def test_the_seams_decision_equals_its_direct_form(
    sensor: SensorModel, varied_frame_pairs: FramePairs
) -> None:
    rng = np.random.default_rng(17)
    accepted = 0
    for laser, plain in varied_frame_pairs:
        result = analyse(laser, sensor, plain)
        faces = list(result.faces)
        rect = sensor.undistort(plain).astype(np.float32)
        rect[~sensor.rectified_valid()] = np.nan
        slopes = rng.uniform(-0.2, 0.2, len(faces))
        for face, slope in zip(faces, slopes, strict=True):
            # seams' lines and a change of cover inside every face
            col, row = result.pixels[(face.start + face.stop) // 2]
            for r in range(sensor.height):
                c = round(col + slope * (r - row))
                if 0 <= c < sensor.width:
                    rect[r, c] *= np.float32(0.6)
                    rect[r, c + 9 : c + 30] += np.float32(12.0)
        rows = result.pixels[:, 1]
        row0 = max(int(rows.min()) - 30, 0)
        for band, start in ((rect, 0), (rect[row0 : int(rows.max()) + 60], row0)):
            args = (band, start, result.points, result.pixels, faces, slopes, sensor.fx)
            for ev in face_evidence(*args):
                for width, ends in ((0, None), (sensor.width, None), (0, (0.006, 0.0065))):
                    extra: tuple[Any, ...] = () if ends is None else (ends,)
                    got = _decide(ev, faces[ev.face], result.points, width, *extra)
                    want = reference_decide(ev, faces[ev.face], result.points, width, *extra)
                    for a, b in zip(got, want, strict=True):
                        assert np.array_equal(a, b)
                    accepted += int(np.count_nonzero(got[0]))
    assert accepted >= 10  # seams accepted, of several kinds
