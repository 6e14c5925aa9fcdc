"""The tree loader on random and mutated files: a tree or `TreeLoadError`, nothing else."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from bookbot_bt.errors import BookbotError
from bookbot_bt.loader import load_tree
from bookbot_bt.registry import load_registry
from tests.fuzz.bounds import FUZZ, bounded

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = [path.read_bytes() for path in sorted((ROOT / "trees").glob("*.yaml"))]
REGISTRY = load_registry()
#: Pieces of YAML that have broken parsers before: anchors, aliases, tags, flow brackets,
#: tabs, NULs, unicode, merge keys, huge numbers, deep nesting.
TOKENS = [
    b"&a ",
    b"*a",
    b"<<: *a",
    b"!!python/object:os.system ",
    b"!!binary ",
    b"{",
    b"}",
    b"[",
    b"]",
    b"\t",
    b"\x00",
    b"\xff\xfe",
    b"\xc3\xa9",
    b": ",
    b"- ",
    b"---\n",
    b"...\n",
    b"? ",
    b"|\n",
    b">\n",
    b"$",
    b"$attempts",
    b"1e999",
    b"-.inf",
    b".nan",
    b"~",
    b"\n  ",
    b"#",
    b"'",
    b'"',
    b"\\",
    b"%YAML 1.1\n",
    b"{a: [" * 40,
    b"subtree: {tree: demo}",
]


@st.composite
def mutated(draw: st.DrawFn) -> bytes:
    text = bytearray(draw(st.sampled_from(SHIPPED)))
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(text)))
        how = draw(st.sampled_from(("insert", "delete", "flip", "cut")))
        if how == "insert":
            text[at:at] = draw(st.sampled_from(TOKENS))
        elif how == "delete":
            del text[at : at + draw(st.integers(1, 40))]
        elif how == "flip" and at < len(text):
            text[at] ^= draw(st.integers(1, 255))
        else:
            del text[at:]
    return bytes(text)


def load(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "fuzzed.yaml"
    path.write_bytes(data)
    bounded(lambda: load_tree(str(path), {}, registry=REGISTRY), (BookbotError,))


@FUZZ
@given(data=mutated())
def test_mutated_shipped_trees(tmp_path_factory: object, data: bytes) -> None:
    load(_tmp(tmp_path_factory), data)


@FUZZ
@given(data=st.binary(max_size=2000))
def test_random_bytes(tmp_path_factory: object, data: bytes) -> None:
    load(_tmp(tmp_path_factory), data)


@FUZZ
@given(text=st.text(alphabet=st.sampled_from(list("abc:-[]{}&*!|>'\"#\n $01.")), max_size=400))
def test_random_yaml_like_text(tmp_path_factory: object, text: str) -> None:
    load(_tmp(tmp_path_factory), b"tree: fuzzed\n" + text.encode())


def _tmp(factory: object) -> Path:
    path: Path = factory.mktemp("fuzz")  # type: ignore[attr-defined]
    return path
