"""Tree files cannot exhaust memory or the stack: size, aliases, depth and node count are
capped, and each breach exits 2 naming the file, the line and the limit, at once."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from bookbot_bt.cli import main
from bookbot_bt.loader.parse import MAX_TREE_NODES
from bookbot_bt.loader.yamlpos import MAX_TREE_BYTES, MAX_YAML_DEPTH, MAX_YAML_VALUES

BILLION_LAUGHS = """tree: laughs
a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]
f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]
g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]
h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]
i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]
root: {success: {}}
"""


def decorator_chain(depth: int) -> str:
    """``depth`` nested `invert` decorators in flow style (a few bytes a level)."""
    return f"tree: deep\nroot: {'{invert: {child: ' * depth}{{success: {{}}}}{'}}' * depth}\n"


def wide_tree(children: int) -> str:
    body = "".join("      - success: {}\n" for _ in range(children))
    return f"tree: wide\nroot:\n  sequence:\n    children:\n{body}"


def refused(path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    start = time.monotonic()
    status = main(["validate", str(path)])
    elapsed_s = time.monotonic() - start
    err = capsys.readouterr().err
    assert status == 2, err
    assert elapsed_s < 5.0, f"took {elapsed_s:.1f} s"  # a hang guard; the bench times it
    assert str(path) in err and "Traceback" not in err
    return err


def test_billion_laughs_is_refused_at_the_line_of_the_breach(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "laughs.yaml"
    path.write_text(BILLION_LAUGHS)
    assert len(BILLION_LAUGHS) < 1000
    err = refused(path, capsys)
    assert f"more than {MAX_YAML_VALUES} values" in err
    assert (
        f"{path}:6:" in err
    )  # the line of `e:` (9**5 values), where the expansion passes the limit


def test_a_300_deep_decorator_chain_is_refused_not_a_recursion_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text(decorator_chain(300))
    err = refused(path, capsys)
    assert f"limit of {MAX_YAML_DEPTH} levels" in err and "RecursionError" not in err


def test_a_chain_within_the_limit_still_loads(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text(decorator_chain(MAX_YAML_DEPTH // 2 - 2))
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err


def test_a_big_file_is_refused_before_parsing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "big.yaml"
    path.write_text(wide_tree(3) + "# " + "x" * (MAX_TREE_BYTES + 10) + "\n")
    err = refused(path, capsys)
    assert f"limit of {MAX_TREE_BYTES} bytes" in err and f"{path}:1:1" in err


def test_too_many_nodes_are_refused_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "wide.yaml"
    path.write_text(wide_tree(MAX_TREE_NODES + 5))
    err = refused(path, capsys)
    assert err.count(f"more than {MAX_TREE_NODES} nodes") == 1


def test_a_tree_that_is_not_utf8_is_an_error_naming_the_byte(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "latin.yaml"
    path.write_bytes("tree: caf\u00e9\nroot: {success: {}}\n".encode("latin-1"))
    err = refused(path, capsys)
    assert "not UTF-8 text: byte 0xe9" in err
