"""The catalogue: made-up records of the simulated books, and CSV files checked by line."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from bookbot_bt.cli import main
from bookbot_bt.config import load_config
from bookbot_bt.drivers.sim.build import build_world
from bookbot_bt.drivers.sim.geometry import extent_at
from bookbot_bt.library.catalogue import (
    COLUMNS,
    CatalogueEntry,
    CatalogueError,
    book_label,
    parse_csv,
    write_csv,
)
from bookbot_bt.serve.simcatalogue import SPINE_HEIGHT_M, sim_catalogue
from bookbot_bt.serve.store import Store

BOARDS = {"A1": 2, "B1": 2}
HEADER = ",".join(COLUMNS)


def test_labels_are_deterministic_and_call_numbers_rise_along_a_board() -> None:
    assert book_label("B1", 1, 3, 0) == book_label("B1", 1, 3, 0)
    assert book_label("B1", 1, 3, 0) != book_label("B1", 1, 3, 1)
    numbers = []
    for index in range(20):
        label = book_label("B1", 1, index, 0)
        assert label.title and label.author and label.call_number
        match = re.match(r"[A-Z]+(\d+)\.(\d+)", label.call_number)
        assert match, label.call_number
        numbers.append((int(match.group(1)), int(match.group(2))))
    whole = [n for n, _ in numbers]
    assert whole == sorted(whole) and len(set(whole)) > 1


def test_the_simulated_catalogue_lists_every_book_with_the_title_on_its_spine() -> None:
    config = load_config(None)
    entries = sim_catalogue(config)
    world = build_world(config)
    by_id = {entry.id: entry for entry in entries}
    assert set(by_id) == set(world.books)
    for book in world.books.values():
        entry = by_id[book.id]
        assert entry.title == book.title != ""
        assert (entry.shelf, entry.board) == (book.shelf, book.board)
        # Where the book was shelved: on its spine at the height the scan's stripe crosses.
        low, high = extent_at(book.section(), np.array([SPINE_HEIGHT_M]))
        assert float(low[0]) - 0.001 <= entry.position_m <= float(high[0]) + 0.001
    assert sim_catalogue(config) == entries
    assert sim_catalogue(config.with_sim(seed=5)) != entries


def test_a_catalogue_file_round_trips() -> None:
    entries = [
        CatalogueEntry("X-1", 'A "quoted", title', "Ann Author", "QA1 .A1", "A1", 0, 0.12),
        CatalogueEntry("X-2", "Ünïcode\u00a0title", "B", "", "B1", 1, -0.3),
    ]
    assert parse_csv(write_csv(entries), boards=BOARDS, half_length_m=0.5) == entries


def test_bad_rows_are_reported_by_line_and_nothing_is_taken() -> None:
    text = "\n".join(
        [
            HEADER,
            "ok-1,Good,Someone,QA1,A1,0,0.1",
            ",No id,Someone,QA1,A1,0,0.1",
            "bad-2,,Someone,QA1,A1,0,0.1",
            "bad-3,Title,Someone,QA1,A1,one,0.1",
            "bad-4,Title,Someone,QA1,A1,0,far",
            "bad-5,Title,Someone,QA1,Z9,0,0.1",
            "bad-6,Title,Someone,QA1,A1,2,0.1",
            "ok-1,Again,Someone,QA1,A1,0,0.1",
            "bad-8,Title,Someone,QA1,A1,0,0.1,extra",
            "bad-9,Title,Someone,QA1,A1,0,9.5",
            "bad-10,Title,Someone,QA1,A1,0,nan",
        ]
    )
    with pytest.raises(CatalogueError) as caught:
        parse_csv(text, "books.csv", BOARDS, half_length_m=0.5)
    problems = dict(caught.value.problems)
    assert sorted(problems) == [3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
    assert "id is empty" in problems[3] and "title is empty" in problems[4]
    assert "board" in problems[5] and "position_m" in problems[6]
    assert "Z9" in problems[7] and "board 2" in problems[8]
    assert "line 2" in problems[9] and "more cells" in problems[10]
    assert "books.csv:3:" in str(caught.value)
    with pytest.raises(CatalogueError, match="lacks position_m"):
        parse_csv("id,title,author,call_number,shelf,board\n", "x.csv")


def test_catalogue_import_and_export_commands(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = tmp_path / "serve.db"
    good = tmp_path / "good.csv"
    good.write_text(HEADER + "\nL-1,The Lantern,Ann,QA1,B1,1,0.05\nL-2,The River,Bo,QA2,A1,0,0.1\n")
    bad = tmp_path / "bad.csv"
    bad.write_text(HEADER + "\nL-3,Fine,Ann,QA1,B1,1,0.05\nL-4,Broken,Bo,QA2,Q7,0,0.1\n")
    assert main(["catalogue", "import", str(bad), "--db", str(db)]) == 2
    assert f"{bad}:3: shelf 'Q7' is not in the library map" in capsys.readouterr().err
    assert main(["catalogue", "import", str(good), "--db", str(db)]) == 0
    assert "imported 2 books" in capsys.readouterr().out
    store = Store(db)
    try:
        total, entries = store.search("lantern", 10, 0)
        assert total == 1 and entries[0].id == "L-1"
        assert store.book("L-3") is None  # nothing of the bad file was taken
    finally:
        store.close()
    assert main(["catalogue", "export", "--db", str(db)]) == 0
    exported = capsys.readouterr().out
    assert exported.splitlines()[0] == HEADER and "L-2,The River" in exported
    assert main(["catalogue", "export"]) == 0
    simulated = parse_csv(capsys.readouterr().out)
    assert len(simulated) > 100


def test_a_new_simulated_catalogue_replaces_the_old_one(tmp_path: Path) -> None:
    store = Store(tmp_path / "serve.db")
    try:
        store.replace_catalogue(sim_catalogue(load_config(None)))
        fresh = sim_catalogue(load_config(None).with_sim(seed=3))
        store.replace_catalogue(fresh, prune=True)
        total, entries = store.search("", 10**6, 0)
        assert total == len(fresh) and entries == sorted(
            fresh, key=lambda e: (e.shelf, e.board, -e.position_m, e.id)
        )
    finally:
        store.close()
