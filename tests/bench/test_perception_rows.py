"""`bookbot bench perception --rows`: a picked row draws the shelves it draws in a full run."""

from __future__ import annotations

import argparse

from bookbot_bt.bench.perception import _rows


def test_a_picked_row_keeps_its_index_in_the_full_list() -> None:
    full = _rows(argparse.Namespace(rows=""))
    picked = _rows(argparse.Namespace(rows="all,seams"))
    assert [row for row in full if row[1] in ("seams", "all")] == picked
    assert picked[-1][0] == len(full) - 1 and picked[-1][1] == "all"
