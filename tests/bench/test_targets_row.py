"""The catalogue's row: the target's call-number neighbours, wrong as a library's record is."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from bookbot_bt.bench.suite import load_suite
from bookbot_bt.bench.targets import ROW_NEIGHBOURS, catalogue_row, choose_target
from bookbot_bt.bench.trial import parameters


def _board(thicknesses_mm: list[float]) -> list[SimpleNamespace]:
    return [SimpleNamespace(thickness_m=t / 1000.0) for t in thicknesses_mm]


def test_the_row_holds_the_target_among_its_neighbours_in_shelf_order() -> None:
    suite = load_suite("paper")
    for seed in range(10):
        entry = choose_target(suite, seed)
        assert 1 <= len(entry.row_m) <= 2 * ROW_NEIGHBOURS + 1
        assert entry.row_m[entry.row_index] == entry.thickness_m
        told = parameters(entry, {"row_m", "row_index", "position_m"}, verify=True)
        assert told["row_m"] == list(entry.row_m) and told["row_index"] == entry.row_index


def test_neighbours_are_recorded_to_the_catalogue_error_with_a_few_misshelved() -> None:
    board = _board([10.0 + 2.0 * i for i in range(21)])  # all different, 2 mm apart
    exact = misplaced = 0
    for seed in range(300):
        row, index = catalogue_row(
            board, 10, 0.030, 0.002, np.random.default_rng(seed), (0.008, 0.06)
        )
        left = list(reversed(row[:index]))
        truth = [board[9 - i].thickness_m for i in range(len(left))]
        if all(abs(a - b) <= 0.0021 for a, b in zip(left, truth, strict=True)):
            exact += 1
        else:
            misplaced += 1
        assert index <= ROW_NEIGHBOURS and len(row) - index - 1 <= ROW_NEIGHBOURS
    # about 1 - (0.95 * 0.95) ** 3 = 26 % of the left halves have a misshelved or absent book
    assert 0.12 < misplaced / 300 < 0.42


def test_a_board_end_cuts_the_row() -> None:
    board = _board([20.0, 30.0, 40.0])
    row, index = catalogue_row(board, 0, 0.020, 0.0, np.random.default_rng(1), (0.008, 0.06))
    assert index == 0 and row[0] == 0.020
