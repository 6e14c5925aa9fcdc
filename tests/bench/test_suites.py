"""Suites are files: the shipped ones load, a wrong one names its file and key."""

from __future__ import annotations

from pathlib import Path

import pytest

from bookbot_bt.bench.suite import load_suite, parse_suite, suite_names
from bookbot_bt.drivers.sim import SimSettings
from bookbot_bt.errors import ConfigError


def test_the_shipped_suites_load_and_their_worlds_are_valid() -> None:
    assert {"easy", "paper", "hard"} <= set(suite_names())
    for name in suite_names():
        suite = load_suite(name)
        assert suite.name == name
        SimSettings.from_mapping(suite.sim)


def test_paper_and_hard_are_the_paper_conditions() -> None:
    paper = SimSettings.from_mapping(load_suite("paper").sim)
    assert paper.waver_m == pytest.approx(0.005) and paper.waver_rot > 0
    assert (paper.fill_min, paper.fill) == (0.8, 1.0)
    assert (paper.thickness_min_m, paper.thickness_max_m) == (0.008, 0.060)
    hard = load_suite("hard")
    settings = SimSettings.from_mapping(hard.sim)
    assert settings.fill_min == 0.9 and settings.gap_max_m <= 0.001
    assert hard.targets.shelves is None and hard.targets.boards is None
    assert hard.targets.end_margin_m == 0.0
    assert settings.render_variation and settings.shelf_offset_m == pytest.approx(0.005)


def test_a_suite_file_in_any_place_loads(tmp_path: Path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("suite: mine\nsim: {waver_mm: 3}\ntargets: {boards: all}\n")
    suite = load_suite(str(path))
    assert suite.name == "mine" and suite.targets.boards is None
    assert suite.faults.kinds == ("stack", "neighbour", "drop")


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("suite: x\nsim: {waver_mm: 90}\n", "sim.waver_mm"),
        ("suite: x\nsim: {wavering: 3}\n", "sim.wavering"),
        ("suite: x\ntargets: {position_error_m: -1}\n", "targets.position_error_m"),
        ("suite: x\ntargets: {shelf: B1}\n", "targets.shelf"),
        ("suite: x\nfaults: {kinds: [gremlin]}\n", "faults.kinds"),
        ("suite: x\ntime: {frame_cost_s: fast}\n", "time.frame_cost_s"),
        ("sim: {}\n", "suite"),
        ("suite: x\nextra: 1\n", "extra"),
    ],
)
def test_a_wrong_suite_names_the_file_and_the_key(tmp_path: Path, text: str, key: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        load_suite(str(path))
    assert error.value.key == key
    assert str(path) in str(error.value)


def test_an_unknown_suite_lists_the_shipped_ones() -> None:
    with pytest.raises(ConfigError, match="paper"):
        load_suite("nosuch")
    with pytest.raises(ConfigError):
        parse_suite(["not", "a", "mapping"])


def test_the_bench_refuses_a_bad_suite_with_exit_status_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import argparse

    from bookbot_bt.bench import fetch_book

    parser = argparse.ArgumentParser()
    fetch_book.add_arguments(parser)
    bad = tmp_path / "bad.yaml"
    bad.write_text("suite: bad\ntargets: {boards: [-1]}\n")
    for suite in ("nosuch", str(bad)):
        args = parser.parse_args(["--suite", suite, "--trials", "1"])
        args.json = False
        assert fetch_book.run(args) == 2
    assert "targets.boards" in capsys.readouterr().err
    args = parser.parse_args(["--trials", "0"])
    args.json = False
    assert fetch_book.run(args) == 2


def test_every_suite_and_mode_gets_clean_and_fault_trials_on_shared_seeds() -> None:
    from bookbot_bt.bench.fetch_book import work_of

    paper = load_suite("paper")
    work = work_of([paper], 8, 100, [True, False], None)
    clean = [(seed, verify) for _, seed, verify, fault, _ in work if not fault]
    faulty = [(seed, fault) for _, seed, verify, fault, _ in work if fault and verify]
    assert sorted(s for s, v in clean if v) == sorted(s for s, v in clean if not v)
    assert [s for s, _ in faulty] == [108, 109]  # their own seeds, after the clean ones
    assert [f for _, f in faulty] == ["stack", "neighbour"]
