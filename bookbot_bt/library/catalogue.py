"""The library's catalogue: what a reader searches, and where each book should stand.

A catalogue entry is what a library holds about a book: its title, author and call number,
and its place (shelf, board, and an approximate ``position_m`` along the board, the shelf
frame's y of the spine's middle when the book was shelved; books drift, so it is where
the book *should* be, not where it is). A real library loads its catalogue from a CSV
file (`read_csv`, columns in `COLUMNS`); the simulated library makes one up with its
books, deterministically from the seed (`book_label`), and prints the titles on the
spines, so the camera's images and the catalogue agree.
"""

from __future__ import annotations

import csv
import io
import math
import random
import zlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from bookbot_bt.library.errors import LibraryError

#: The columns of a catalogue CSV file, in this order in `bookbot catalogue import`'s help.
COLUMNS = ("id", "title", "author", "call_number", "shelf", "board", "position_m")

#: Longest text a catalogue field may hold (characters).
MAX_FIELD_CHARS = {"id": 64, "title": 300, "author": 200, "call_number": 64, "shelf": 32}

_ADJECTIVES = (
    "Silent", "Hidden", "Northern", "Broken", "Golden", "Quiet", "Distant", "Burning",
    "Wandering", "Forgotten", "Iron", "Paper", "Winter", "Summer", "Crimson", "Patient",
    "Last", "First", "Invisible", "Small", "Restless", "Salt", "Glass", "Midnight",
)  # fmt: skip
_NOUNS = (
    "River", "Garden", "Archive", "Harbour", "Mountain", "Library", "Machine", "Orchard",
    "Lighthouse", "Atlas", "Empire", "Voyage", "Signal", "Forest", "Island", "Compass",
    "Cathedral", "Letters", "Tide", "Meridian", "Lantern", "Engine", "Winter", "Clock",
)  # fmt: skip
_SUBJECTS = (
    "Optics", "Kinematics", "Probability", "Navigation", "Botany", "Cartography",
    "Thermodynamics", "Linguistics", "Astronomy", "Geology", "Economics", "Typography",
    "Mechanics", "Acoustics", "Bookbinding", "Topology", "Ornithology", "Ethics",
)  # fmt: skip
_FIRST = (
    "Ada", "Alan", "Clara", "David", "Elena", "Farid", "Grace", "Hiro", "Ines", "Jonas",
    "Karin", "Luis", "Maya", "Nils", "Olga", "Pavel", "Rosa", "Samir", "Tove", "Yusuf",
)  # fmt: skip
_LAST = (
    "Abbott", "Berg", "Castillo", "Dubois", "Eriksen", "Fontaine", "Gallagher", "Haddad",
    "Ivanova", "Jensen", "Kowalski", "Lindqvist", "Moreau", "Nakamura", "Okafor", "Petrov",
    "Quinn", "Rossi", "Sato", "Tanaka", "Urquhart", "Vance", "Weber", "Young", "Zeller",
)  # fmt: skip
#: Library of Congress classes a board is given (one per board; numbers rise along it).
_CLASSES = ("QA", "QC", "QD", "QH", "TJ", "PR", "PS", "PQ", "HB", "BF", "GA", "ND", "Z")


class CatalogueError(LibraryError):
    """A catalogue file with bad rows; ``problems`` lists them as (line, message)."""

    def __init__(self, source: str, problems: list[tuple[int, str]]) -> None:
        self.source = source
        self.problems = tuple(problems)
        lines = "\n".join(f"{source}:{line}: {message}" for line, message in problems)
        super().__init__(f"{len(problems)} bad row(s) in {source}:\n{lines}")


@dataclass(frozen=True)
class BookLabel:
    """What is printed on a spine and held in the catalogue."""

    title: str
    author: str
    call_number: str


@dataclass(frozen=True)
class CatalogueEntry:
    """One book of the catalogue.

    Attributes:
        id: the library's id of the book (the simulation's ``SHELF-BOARD-INDEX``).
        title, author, call_number: the book's record.
        shelf, board: where it is shelved (board 0 = the lowest).
        position_m: approximate shelf-frame y of the spine's middle along the board
            (+ = left as one faces the shelf), where the book should stand.
    """

    id: str
    title: str
    author: str
    call_number: str
    shelf: str
    board: int
    position_m: float

    def as_json(self) -> dict[str, str | int | float]:
        return {
            "id": self.id,
            "title": self.title,
            "author": self.author,
            "call_number": self.call_number,
            "shelf": self.shelf,
            "board": self.board,
            "position_m": round(self.position_m, 4),
        }


def book_label(shelf: str, board: int, index: int, seed: int) -> BookLabel:
    """The made-up record of the ``index``-th book from the left of a simulated board.

    Deterministic in its arguments; call numbers rise from left to right along a board, as
    a library shelves them.
    """
    rng = random.Random(zlib.crc32(f"{seed}/{shelf}/{board}/{index}".encode()))
    board_rng = random.Random(zlib.crc32(f"{seed}/{shelf}/{board}".encode()))
    form = rng.randrange(4)
    adjective, noun = rng.choice(_ADJECTIVES), rng.choice(_NOUNS)
    if form == 0:
        title = f"The {adjective} {noun}"
    elif form == 1:
        title = f"A History of {rng.choice(_SUBJECTS)}"
    elif form == 2:
        title = f"{noun} of the {adjective} {rng.choice(_NOUNS)}"
    else:
        title = f"{rng.choice(_SUBJECTS)} for the {adjective} {noun}"
    first, last = rng.choice(_FIRST), rng.choice(_LAST)
    author = f"{first} {last}"
    letters = board_rng.choice(_CLASSES)
    number = board_rng.randrange(10, 900) + index * (1 + board_rng.randrange(3))
    cutter = f"{last[0]}{rng.randrange(10, 99)}"
    call_number = f"{letters}{number}.{rng.randrange(10, 99)} .{cutter} {rng.randrange(1950, 2025)}"
    return BookLabel(title=title, author=author, call_number=call_number)


def read_csv(
    path: str | Path, boards: Mapping[str, int] | None = None, *, half_length_m: float = math.inf
) -> list[CatalogueEntry]:
    """Read a catalogue CSV (UTF-8, a header row naming `COLUMNS` in any order).

    Args:
        path: the file.
        boards: shelf id -> number of boards, to check each row's place against the map.
        half_length_m: the largest ``|position_m|`` a board allows.

    Raises:
        CatalogueError: every bad row at once, by line number (the header is line 1).
    """
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        raise CatalogueError(str(file), [(0, f"cannot read the file: {error}")]) from error
    return parse_csv(text, str(file), boards, half_length_m=half_length_m)


def parse_csv(
    text: str,
    source: str = "<csv>",
    boards: Mapping[str, int] | None = None,
    *,
    half_length_m: float = math.inf,
) -> list[CatalogueEntry]:
    """`read_csv` on text already read (``source`` names it in messages)."""
    reader = csv.DictReader(io.StringIO(text, newline=""))
    header = [name.strip() for name in reader.fieldnames or []]
    missing = [name for name in COLUMNS if name not in header]
    if missing:
        raise CatalogueError(source, [(1, f"the header lacks {', '.join(missing)}")])
    reader.fieldnames = header
    entries: list[CatalogueEntry] = []
    problems: list[tuple[int, str]] = []
    seen: dict[str, int] = {}
    for row in reader:
        line = reader.line_num
        entry = _entry(row, boards, half_length_m)
        if isinstance(entry, str):
            problems.append((line, entry))
        elif entry.id in seen:
            problems.append((line, f"id {entry.id!r} already on line {seen[entry.id]}"))
        else:
            seen[entry.id] = line
            entries.append(entry)
    if problems:
        raise CatalogueError(source, problems)
    return entries


def _entry(
    row: Mapping[str, str | None], boards: Mapping[str, int] | None, half_length_m: float
) -> CatalogueEntry | str:
    if None in row:  # DictReader's key for extra cells
        return f"more cells than the {len(COLUMNS)} columns of the header"
    values = {name: (row.get(name) or "").strip() for name in COLUMNS}
    for name, limit in MAX_FIELD_CHARS.items():
        if not values[name] and name != "call_number":
            return f"{name} is empty"
        if len(values[name]) > limit:
            return f"{name} is longer than {limit} characters"
    try:
        board = int(values["board"])
    except ValueError:
        return f"board must be a whole number, got {values['board']!r}"
    try:
        position_m = float(values["position_m"])
    except ValueError:
        return f"position_m must be a number (metres), got {values['position_m']!r}"
    if not math.isfinite(position_m) or abs(position_m) > half_length_m:
        return f"position_m must be within +-{half_length_m:g} m, got {values['position_m']}"
    shelf = values["shelf"]
    if boards is not None:
        if shelf not in boards:
            return f"shelf {shelf!r} is not in the library map (shelves: {', '.join(boards)})"
        if not 0 <= board < boards[shelf]:
            return f"board {board} of shelf {shelf} does not exist (0 to {boards[shelf] - 1})"
    elif board < 0:
        return f"board must not be negative, got {board}"
    return CatalogueEntry(
        id=values["id"],
        title=values["title"],
        author=values["author"],
        call_number=values["call_number"],
        shelf=shelf,
        board=board,
        position_m=position_m,
    )


def write_csv(entries: Iterable[CatalogueEntry]) -> str:
    """The CSV text of ``entries`` (what `read_csv` reads back)."""
    out = io.StringIO(newline="")
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for entry in entries:
        row = entry.as_json()
        writer.writerow([row[name] for name in COLUMNS])
    return out.getvalue()
