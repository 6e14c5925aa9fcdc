"""`bookbot catalogue import|export`: the service's catalogue of books (docs/serve.md)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from bookbot_bt.commands.numbers import MAX_SEED, whole

DEFAULT_DB = "bookbot-serve.db"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "catalogue",
        help="import a library's catalogue (CSV) into the service's database, or export one",
        description="Exit status: 0 success, 2 a bad file or row (nothing is imported then).",
    )
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    importing = actions.add_parser(
        "import",
        help="check a CSV file and put its books in the catalogue",
        description="Columns (a header row, any order): id, title, author, call_number, "
        "shelf, board, position_m. Every row is checked against the library map of "
        "--config; bad rows are reported by line and nothing is imported.",
    )
    importing.add_argument("file", metavar="FILE.csv", help="the catalogue (UTF-8 CSV)")
    importing.add_argument(
        "--db", default=DEFAULT_DB, metavar="PATH", help=f"SQLite file ({DEFAULT_DB})"
    )
    importing.add_argument("--config", metavar="FILE", help="robot configuration (its library map)")
    importing.set_defaults(handler=handle_import)
    exporting = actions.add_parser(
        "export", help="print the simulated library's catalogue as CSV (or the database's)"
    )
    exporting.add_argument("--db", metavar="PATH", help="print this database's catalogue instead")
    exporting.add_argument("--config", metavar="FILE", help="robot configuration")
    exporting.add_argument("--seed", type=whole(0, MAX_SEED), help="the simulation's seed")
    exporting.set_defaults(handler=handle_export)


def handle_import(args: argparse.Namespace) -> int:
    from bookbot_bt.library import LibraryMap
    from bookbot_bt.library.catalogue import CatalogueError, read_csv
    from bookbot_bt.serve.setup import open_store, robot_config

    config = robot_config(args.config)
    library = LibraryMap.load(config.library_path)
    boards = {shelf.id: len(shelf.boards) for shelf in library.shelves.values()}
    half_m = max(shelf.length_m for shelf in library.shelves.values()) / 2.0
    try:
        entries = read_csv(args.file, boards, half_length_m=half_m)
    except CatalogueError as error:
        for line, message in error.problems:
            print(f"{error.source}:{line}: {message}", file=sys.stderr)
        print(
            f"bookbot catalogue: {len(error.problems)} bad row(s); nothing imported",
            file=sys.stderr,
        )
        return 2
    store = open_store(args.db)
    try:
        count = store.replace_catalogue(entries)
        total = store.catalogue_size()
    finally:
        store.close()
    print(f"imported {count} books into {args.db} ({total} in its catalogue)")
    return 0


def handle_export(args: argparse.Namespace) -> int:
    from bookbot_bt.library.catalogue import write_csv
    from bookbot_bt.serve.setup import open_store, robot_config

    if args.db is not None:
        store = open_store(args.db)
        try:
            _, entries = store.search("", limit=10**9, offset=0)
        finally:
            store.close()
    else:
        from bookbot_bt.serve.simcatalogue import sim_catalogue

        config = robot_config(args.config, args.seed)
        if not config.simulated:
            print("bookbot catalogue export: the robot is not simulated; use --db", file=sys.stderr)
            return 2
        entries = sim_catalogue(config)
    sys.stdout.write(write_csv(entries))
    return 0
