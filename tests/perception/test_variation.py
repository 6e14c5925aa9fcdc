"""The randomised renderer: seeded and frozen draws, each factor in its range."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from bookbot_bt.perception import SensorModel
from bookbot_bt.perception.render import (
    FACTORS,
    BookBox,
    BookLook,
    Mural,
    RenderOptions,
    RenderVariation,
    ShelfScene,
    book_pose,
    render_pair,
    scan_pose,
    translation,
    varied_shelf,
    varied_view,
)
from bookbot_bt.perception.render.shelves import _clearance, _section
from bookbot_bt.perception.render.variation import PIXEL_AT_SPINE_M
from tests.perception.conftest import SENSOR_PATH


def _gaps_m(scene: ShelfScene) -> list[float]:
    """Clearances between neighbours at the board (their bottom corners)."""
    out = []
    for a, b in zip(scene.books, scene.books[1:], strict=False):
        out.append(float(_section(a)[:, 0].min() - _section(b)[:, 0].max()))
    return out


def test_draws_are_seeded_and_frozen() -> None:
    a = RenderVariation.sample(np.random.default_rng(5))
    b = RenderVariation.sample(np.random.default_rng(5))
    assert a == b
    assert a != RenderVariation.sample(np.random.default_rng(6))
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.camera_scale = (1.0, 1.0)  # type: ignore[misc]
    with pytest.raises(ValueError, match="glare"):
        RenderVariation.sample(np.random.default_rng(0), factors=("noise", "glare"))


def test_a_factor_draws_the_same_value_alone_and_in_the_mix() -> None:
    alone = RenderVariation.sample(np.random.default_rng(3), factors=("stripe",))
    mix = RenderVariation.sample(np.random.default_rng(3))
    assert alone.options.sheet_sigma_m == mix.options.sheet_sigma_m
    assert alone.options.noise_sigma != mix.options.noise_sigma or "noise" not in alone.factors


def test_the_nominal_variation_is_the_plain_renderer(sensor: SensorModel) -> None:
    book = BookBox(translation(0.0, 0.0, 0.0), 0.03, 0.25, 0.18, title_seed=4)
    scene, T = ShelfScene((book,)), scan_pose(0.0)
    varied = RenderVariation().render(scene, T, sensor, np.random.default_rng(2))
    plain = render_pair(scene, T, sensor, np.random.default_rng(2))
    assert np.array_equal(varied[0], plain[0]) and np.array_equal(varied[1], plain[1])


def test_frame_factors_stay_in_their_ranges(sensor: SensorModel) -> None:
    for seed in range(30):
        v = RenderVariation.sample(np.random.default_rng(seed))
        fwhm_px = v.options.sheet_sigma_m * 2.355 / PIXEL_AT_SPINE_M
        assert 1.0 <= fwhm_px <= 6.0
        assert 1.0 <= v.options.motion_blur_px <= 2.0
        assert 1.0 <= v.options.noise_sigma <= 6.0
        assert all(abs(s - 1.0) <= 0.01 for s in v.camera_scale)
        true = v.true_sensor(sensor)
        angle = math.acos(min(1.0, float(true.laser_normal @ sensor.laser_normal)))
        assert angle <= math.radians(0.3 * math.sqrt(2)) + 1e-9
        # the projector stays where it is: the true plane still passes through it
        p0 = sensor.projector_origin
        assert abs(float(true.laser_normal @ p0) - true.laser_offset_m) < 1e-12
        assert abs(true.fx / sensor.fx - 1.0) <= 0.01
    assert RenderVariation().true_sensor(sensor) is sensor


def test_auto_exposure_keeps_covers_below_saturation(sensor: SensorModel) -> None:
    white = BookBox(translation(0.0, 0.0, 0.0), 0.04, 0.25, 0.18, albedo=0.85, title_seed=1)
    bright = RenderVariation(RenderOptions(exposure=600.0, noise_sigma=0.0))
    _, plain = bright.render(ShelfScene((white,)), scan_pose(0.0), sensor, np.random.default_rng(0))
    assert 200 < int(np.percentile(plain, 99.5)) < 255


def test_geometry_factors_span_their_ranges() -> None:
    rng = np.random.default_rng(8)
    thick = [b.thickness_m for _ in range(6) for b in varied_shelf(rng, ("sizes",)).books]
    assert min(thick) < 0.010 and max(thick) > 0.055 and min(thick) >= 0.006
    leans = [abs(b.lean) for _ in range(6) for b in varied_shelf(rng, ("leans",)).books]
    assert max(leans) > math.radians(22) and max(leans) <= math.radians(30) + 1e-9
    full = varied_shelf(rng, ("fill",))
    assert max(_gaps_m(full)) < 3.5e-4
    gaps = [g for _ in range(4) for g in _gaps_m(varied_shelf(rng, ("gaps",)))]
    assert max(gaps) <= 0.0101 and max(gaps) > 0.007
    radii = [b.edge_radius_m for _ in range(4) for b in varied_shelf(rng, ("profile",)).books]
    assert min(radii) == 0.0 and max(radii) > 0.004
    ends = varied_shelf(rng, ("ends",))
    assert ends.shelf_length_m / 2 - _section(ends.books[0])[:, 0].max() < 1e-3
    T = varied_view(rng, ends, ("ends",))
    assert abs(T[1, 3]) > ends.shelf_length_m / 2 - 0.14


def test_a_leaning_book_rests_on_its_neighbour() -> None:
    rng = np.random.default_rng(2)
    leaning = 0
    for _ in range(5):
        scene = varied_shelf(rng, ("leans",))
        for prev, book in zip(scene.books, scene.books[1:], strict=False):
            if book.lean > math.radians(3) or prev.lean < -math.radians(3):
                leaning += 1  # it leans onto its left neighbour, or props its right-leaner
                assert abs(_clearance(_section(prev), _section(book))) < 1e-6
    assert leaning >= 5


def test_looks_are_drawn_and_kept_by_a_moved_book() -> None:
    rng = np.random.default_rng(1)
    looks = [BookLook.sample(rng, FACTORS) for _ in range(60)]
    albedos = [look.albedo for look in looks]
    assert min(albedos) < 0.1 and max(albedos) > 0.65
    assert any(look.gloss > 0 for look in looks) and any(look.title for look in looks)
    assert len({look.pattern for look in looks}) >= 4
    book = looks[0].apply(BookBox(translation(0.0, 0.0, 0.0), 0.03, 0.25, 0.18, title_seed=2))
    moved = book.moved(book_pose(0.0, 0.01, 0.2, 0.03))
    assert moved.gloss == book.gloss and moved.texture is book.texture
    assert moved.lean == pytest.approx(0.2)


def test_a_given_title_is_printed_on_the_spine() -> None:
    kwargs = {"thickness_m": 0.04, "height_m": 0.25, "depth_m": 0.18, "title_seed": 3}
    random = BookBox(translation(0.0, 0.0, 0.0), **kwargs)  # type: ignore[arg-type]
    given = BookBox(translation(0.0, 0.0, 0.0), title="MOBY DICK", **kwargs)  # type: ignore[arg-type]
    other = BookBox(translation(0.0, 0.0, 0.0), title="EMMA", **kwargs)  # type: ignore[arg-type]
    assert not np.array_equal(random.texture, given.texture)
    assert not np.array_equal(given.texture, other.texture)
    inked = np.abs(given.texture - random.texture) > 0.2
    assert inked.sum() > 200  # letters, in the middle band of the spine
    cols = np.nonzero(inked.any(axis=0))[0]
    assert cols.min() > 5 and cols.max() < given.texture.shape[1] - 6


def test_glossy_spines_show_a_streak_and_murals_cross_seams(sensor: SensorModel) -> None:
    opts = RenderOptions(noise_sigma=0.0)
    T, rng = scan_pose(0.0), np.random.default_rng(0)
    kw = {"thickness_m": 0.03, "height_m": 0.25, "depth_m": 0.18, "edge_radius_m": 0.005}
    matte = BookBox(translation(0.0, 0.0, 0.0), **kw)  # type: ignore[arg-type]
    glossy = BookBox(translation(0.0, 0.0, 0.0), gloss=1.0, **kw)  # type: ignore[arg-type]
    _, a = render_pair(ShelfScene((matte,)), T, sensor, rng, opts)
    _, b = render_pair(ShelfScene((glossy,)), T, sensor, rng, opts)
    assert int(b.max()) > int(a.max()) + 30
    left = BookBox(translation(0.0, 0.015, 0.0), 0.03, 0.25, 0.18, title_seed=1)
    right = BookBox(translation(0.0, -0.015, 0.0), 0.03, 0.25, 0.18, title_seed=2)
    mural = Mural(0.03, -0.03, 0.15, 0.17, "IIIIIIIIIIII", ink=0.3)
    _, with_mural = render_pair(ShelfScene((left, right), murals=(mural,)), T, sensor, rng, opts)
    _, without = render_pair(ShelfScene((left, right)), T, sensor, rng, opts)
    changed = np.abs(with_mural.astype(int) - without.astype(int)) > 20
    cols = np.nonzero(changed.any(axis=0))[0]
    centre = sensor.project(np.array([[0.25 + 0.0, 0.0, 0.16 - T[2, 3]]]))[0, 0]
    assert cols.min() < centre - 20 and cols.max() > centre + 20


def test_the_true_sensor_is_made_once_per_variation_and_nominal_sensor(
    sensor: SensorModel,
) -> None:
    v = RenderVariation.sample(np.random.default_rng(3))
    true = v.true_sensor(sensor)
    assert true is not sensor
    assert v.true_sensor(sensor) is true  # its cached rays and maps are kept
    other = SensorModel.from_yaml(SENSOR_PATH)
    again = v.true_sensor(other)
    assert again is not true  # another nominal sensor gets its own
    assert np.array_equal(again.camera_matrix, true.camera_matrix)
    assert v == dataclasses.replace(v)  # the memo is not a field
