"""The method on shelves it was not built on: every variation factor of the package's
renderer (fixed test seeds, not the benchmark's), a second independent renderer, burnt-out
and missing stripes, and the benchmark's command."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from bookbot_bt.cli import main
from bookbot_bt.perception import SensorModel, locate_books
from bookbot_bt.perception.evaluate import Score, stripe_seen, varied_frames
from bookbot_bt.perception.render import (
    FACTORS,
    BookBox,
    RenderOptions,
    ShelfScene,
    ground_truth,
    render_pair,
    scan_pose,
    translation,
)
from tests.perception import independent_renderer as independent

#: Factors whose errors no method can remove from one frame pair: a wrong calibration
#: moves every point (fx off by 1 % moves y by 1 %).
UNOBSERVABLE = {"calibration"}


@pytest.mark.parametrize("factor", list(FACTORS))
def test_each_factor_alone_keeps_the_books(sensor: SensorModel, factor: str) -> None:
    score = Score()
    row = list(FACTORS).index(factor)
    for i in range(2):
        laser, plain, truths, lit = varied_frames([7, row, i], (factor,), sensor)
        score.add(locate_books(laser, sensor, plain), truths, lit)
    s = score.summary()
    assert s["books"] >= 6
    assert s["recall"] >= 0.85 and s["precision"] >= 0.9
    assert s["lean_median_deg"] <= 0.5
    if factor not in UNOBSERVABLE:
        assert s["boundary_median_mm"] <= 0.6
        assert s["thickness_median_mm"] <= 1.2


def test_a_second_independent_renderer_gives_the_books_too(sensor: SensorModel) -> None:
    fit, paper = Score(), Score()
    for i in range(4):
        rng = np.random.default_rng([21, i])
        spines = independent.random_spines(rng, -0.009)
        laser, plain = independent.render(spines, sensor, rng)
        truths = independent.truths(spines, sensor)
        lit = stripe_seen(truths, laser, plain)
        fit.add(locate_books(laser, sensor, plain), truths, lit)
        paper.add(locate_books(laser, sensor, plain, method="paper"), truths, lit)
    s, p = fit.summary(), paper.summary()
    assert s["books"] >= 15
    assert s["recall"] >= 0.85 and s["precision"] >= 0.85
    assert s["lean_median_deg"] <= 0.5
    assert s["boundary_median_mm"] <= 1.0
    assert s["boundary_median_mm"] < p["boundary_median_mm"]
    assert s["lean_p95_deg"] < p["lean_p95_deg"]


def test_a_burnt_out_cover_gives_no_wrong_number(sensor: SensorModel) -> None:
    white = BookBox(translation(0.0, 0.0, 0.0), 0.04, 0.25, 0.18, albedo=0.88, title_seed=1)
    grey = BookBox(translation(0.0, -0.045, 0.0), 0.035, 0.25, 0.18, albedo=0.3, title_seed=2)
    scene, T = ShelfScene((white, grey)), scan_pose(0.0)
    opts = RenderOptions(exposure=420.0, noise_sigma=1.0)
    laser, plain = render_pair(scene, T, sensor, np.random.default_rng(0), opts)
    truths = ground_truth(scene, T, sensor)
    assert int(np.percentile(plain, 99)) >= 250  # the white cover is burnt out
    books = locate_books(laser, sensor, plain)
    for book in books:
        truth = min(truths, key=lambda t: abs(t.y_left + t.y_right - book.y_center * 2))
        wrong = abs(book.y_left - truth.y_left) > 0.002 or abs(book.y_right - truth.y_right) > 0.002
        assert book.stripe != "ok" or not wrong
    assert any(abs(b.thickness - 0.035) < 0.002 for b in books)  # the grey book is measured


@pytest.mark.parametrize("albedo", [0.0, 0.02])
def test_a_black_spine_is_skipped_or_measured_and_its_neighbours_kept(
    sensor: SensorModel, albedo: float
) -> None:
    books = (
        BookBox(translation(0.0, 0.04, 0.0), 0.03, 0.25, 0.18, albedo=0.4, title_seed=1),
        BookBox(translation(0.0, 0.0, 0.0), 0.03, 0.25, 0.18, albedo=albedo, title_seed=2),
        BookBox(translation(0.0, -0.04, 0.0), 0.03, 0.25, 0.18, albedo=0.4, title_seed=3),
    )
    scene, T = ShelfScene(books), scan_pose(0.0)
    laser, plain = render_pair(scene, T, sensor, np.random.default_rng(1))
    truths = ground_truth(scene, T, sensor)
    assert stripe_seen(truths, laser, plain) == [True, False, True]
    found = locate_books(laser, sensor, plain)
    # no stripe at all (albedo 0): skipped; a stripe of a few grey levels (albedo 0.02,
    # under the fixed levels, found by the matched filter): measured and flagged weak
    assert len(found) == (2 if albedo == 0.0 else 3)
    for book in found:
        truth = min(truths, key=lambda t: abs(t.y_left + t.y_right - 2 * book.y_center))
        assert abs(book.thickness - 0.03) < 0.0015
        assert abs(book.y_center - 0.5 * (truth.y_left + truth.y_right)) < 0.0015
        assert book.stripe == ("weak" if truth is truths[1] else "ok")


def test_poses_carry_boundary_kinds_confidences_and_radii(sensor: SensorModel) -> None:
    laser, plain, _, _ = varied_frames([8, 0], ("seams",), sensor)
    books = locate_books(laser, sensor, plain)
    assert books
    kinds = {b.kind_left for b in books} | {b.kind_right for b in books}
    assert kinds <= {"gap", "groove", "seam", "border"}
    for b in books:
        assert 0.0 <= b.confidence_left <= 1.0 and 0.0 <= b.confidence_right <= 1.0
        assert 0.0 <= b.radius_left_m <= 0.0065 or math.isnan(b.radius_left_m)
        assert b.to_json()["kind_left"] == b.kind_left


def test_the_benchmark_reports_a_row_per_factor(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "bench",
            "perception",
            "--scenes",
            "1",
            "--mix-scenes",
            "1",
            "--rows",
            "nominal,gaps,all",
            "--no-stripe-study",
            "--json",
        ]
    )
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert list(report["rows"]) == ["nominal", "gaps", "all"]
    mix = report["rows"]["all"]
    assert {"fit", "paper", "laser_only"} <= set(mix)
    assert mix["fit"]["ratio_to_bare"] > 0 and report["bare_passes_ms"] > 0
