"""The `bookbot` command through subprocesses: exit statuses and what it prints."""

from __future__ import annotations

import json
import shutil
import textwrap
from pathlib import Path

import pytest
import yaml

from bookbot_bt.loader import project_trees_dir
from tests.cli.conftest import Bookbot


def write(path: Path, text: str) -> Path:
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def test_help_lists_the_commands(bookbot: Bookbot) -> None:
    result = bookbot("--help")
    assert result.returncode == 0
    for command in ("run", "validate", "show", "skills", "schema", "replay", "bench"):
        assert command in result.stdout


def test_validate_every_shipped_tree(bookbot: Bookbot) -> None:
    result = bookbot("validate")
    assert result.returncode == 0, result.stderr
    shipped = sorted(p.stem for p in project_trees_dir().glob("*.yaml"))
    assert [line.split()[1] for line in result.stdout.splitlines()] == sorted(shipped)


def test_validate_reports_errors_and_exits_2(bookbot: Bookbot, tmp_path: Path) -> None:
    good = write(tmp_path / "good.yaml", "tree: good\nroot: {success: {}}\n")
    bad = write(tmp_path / "bad.yaml", "tree: bad\nroot: {sucess: {}}\n")
    result = bookbot("validate", str(good), str(bad))
    assert result.returncode == 2
    assert "ok  good  (good.yaml)" in result.stdout  # relative to the working directory
    assert f"{bad}:2:8: unknown node kind or skill 'sucess'" in result.stderr
    assert bookbot("validate", str(good)).returncode == 0


def test_trees_are_found_in_bookbot_trees_first(bookbot: Bookbot, tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    write(mine / "hello.yaml", "tree: hello\nroot: {log: {message: from BOOKBOT_TREES}}\n")
    result = bookbot(
        "run", "hello", "--quiet", "--log-level", "info", env={"BOOKBOT_TREES": str(mine)}
    )
    assert result.returncode == 0, result.stderr
    assert "hello: SUCCESS in 1 ticks" in result.stdout
    assert "from BOOKBOT_TREES" in result.stderr


def test_run_exit_statuses(bookbot: Bookbot, tmp_path: Path) -> None:
    ok = write(tmp_path / "ok.yaml", "tree: ok\nroot: {success: {}}\n")
    no = write(tmp_path / "no.yaml", "tree: no\nroot: {failure: {reason: nope}}\n")
    forever = write(tmp_path / "forever.yaml", "tree: forever\nroot: {running: {}}\n")
    assert bookbot("run", str(ok), "--quiet").returncode == 0
    assert bookbot("run", str(no), "--quiet").returncode == 1
    assert bookbot("run", str(forever), "--timeout", "2", "--quiet").returncode == 124
    missing = bookbot("run", "no_such_tree_at_all")
    assert missing.returncode == 2 and "no such tree" in missing.stderr
    bad_param = bookbot("run", str(ok), "--param", "speed=3")
    assert bad_param.returncode == 2
    assert "tree ok has no parameter 'speed'; its parameters: none" in bad_param.stderr
    bad_config = write(tmp_path / "robot.yaml", "devices: {base: {url: nowhere}}\n")
    result = bookbot("run", str(ok), "--config", str(bad_config))
    assert result.returncode == 2 and "robot.yaml: devices.base.url" in result.stderr


def test_run_json_summary(bookbot: Bookbot, tmp_path: Path) -> None:
    tree = write(tmp_path / "j.yaml", "tree: j\nroot: {wait: {seconds: 1}}\n")
    result = bookbot("run", str(tree), "--json", "--rate", "10")
    summary = json.loads(result.stdout)
    assert summary["result"] == "SUCCESS" and summary["ticks"] == 11
    assert summary["clock_s"] == pytest.approx(1.0)


def test_skills_lists_and_shows(bookbot: Bookbot) -> None:
    listing = bookbot("skills")
    assert listing.returncode == 0
    assert "wait: Stay RUNNING for a time" in listing.stdout
    assert "seconds: float = 1.0 s, in [0, inf] s: how long to wait" in listing.stdout
    one = bookbot("skills", "set")
    assert one.returncode == 0 and "key: str required" in one.stdout
    wrong = bookbot("skills", "wiat")
    assert wrong.returncode == 2 and "did you mean wait" in wrong.stderr


def test_schema_accepts_every_shipped_tree_and_rejects_a_bad_one(bookbot: Bookbot) -> None:
    import jsonschema

    result = bookbot("schema")
    assert result.returncode == 0
    schema = json.loads(result.stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    trees = sorted(project_trees_dir().glob("*.yaml"))
    for path in trees:
        errors = list(validator.iter_errors(yaml.safe_load(path.read_text())))
        assert not errors, f"{path}: {errors[0].message}"
    bad = {"tree": "x", "root": {"wait": {"seconds": "soon"}}}
    assert list(validator.iter_errors(bad))
    assert not list(validator.iter_errors({"tree": "x", "root": {"wait": {"seconds": "3 ms"}}}))


def test_show_text_and_blackboard(bookbot: Bookbot, tmp_path: Path) -> None:
    tree = write(
        tmp_path / "s.yaml",
        """
        tree: s
        root:
          sequence:
            name: Top
            children:
              - set: {key: /a, value: 1}
              - check: {key: /a, equals: 1}
        """,
    )
    text = bookbot("show", str(tree), "--format", "ascii", "--blackboard")
    assert text.returncode == 0
    assert "Top" in text.stdout and "Check" in text.stdout
    assert "writes /a" in text.stdout and "reads  /a" in text.stdout
    dot = bookbot("show", str(tree), "--format", "dot")
    assert dot.returncode == 0 and dot.stdout.startswith("digraph")


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz `dot` is not installed")
@pytest.mark.parametrize("fmt", ["svg", "png"])
def test_show_svg_png(bookbot: Bookbot, tmp_path: Path, fmt: str) -> None:
    tree = write(tmp_path / "g.yaml", "tree: g\nroot: {sequence: [{success: {}}]}\n")
    out = tmp_path / f"g.{fmt}"
    result = bookbot("show", str(tree), "--format", fmt, "-o", str(out), "--blackboard")
    assert result.returncode == 0, result.stderr
    data = out.read_bytes()
    assert data.startswith(b"\x89PNG") if fmt == "png" else b"<svg" in data


def test_show_without_graphviz_says_how_to_install(bookbot: Bookbot, tmp_path: Path) -> None:
    tree = write(tmp_path / "g.yaml", "tree: g\nroot: {success: {}}\n")
    out = tmp_path / "g.svg"
    result = bookbot("show", str(tree), "--format", "svg", "-o", str(out), env={"PATH": ""})
    assert result.returncode == 1
    assert "apt-get install graphviz" in result.stderr
    assert (tmp_path / "g.dot").read_text().startswith("digraph")


def test_help_and_validate_do_not_import_opencv_or_pinocchio(bookbot: Bookbot) -> None:
    probe = (
        "import sys\n"
        "from bookbot_bt import cli\n"
        "cli.build_parser()\n"
        "from bookbot_bt.loader import check_tree, available_trees\n"
        "[check_tree(n) for n in available_trees()]\n"
        "heavy = sorted(m for m in ('cv2', 'pinocchio', 'coal') if m in sys.modules)\n"
        "print(heavy)\n"
    )
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=False
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_replay_timeline_and_tick(bookbot: Bookbot, tmp_path: Path) -> None:
    tree = write(
        tmp_path / "rp.yaml",
        "tree: rp\nroot:\n  sequence: [{wait: {name: Pause, seconds: 0.2}}, {success: {}}]\n",
    )
    record = tmp_path / "rp.jsonl"
    assert (
        bookbot("run", str(tree), "--quiet", "--rate", "10", "--record", str(record)).returncode
        == 0
    )
    timeline = bookbot("replay", str(record))
    assert timeline.returncode == 0
    assert "Pause: RUNNING  (0.20 s left)" in timeline.stdout
    assert "SUCCESS after 3 ticks" in timeline.stdout
    at = bookbot("replay", str(record), "--at", "2")
    assert "[*] Pause (wait)" in at.stdout
    dot = bookbot("replay", str(record), "--at", "3", "--format", "dot")
    assert dot.returncode == 0 and "palegreen" in dot.stdout  # finished nodes are green
    broken = tmp_path / "broken.jsonl"
    broken.write_text('{"type": "tick"}\n')
    bad = bookbot("replay", str(broken))
    assert bad.returncode == 2 and "not a bookbot recording" in bad.stderr


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz `dot` is not installed")
def test_replay_svg_at_a_tick(bookbot: Bookbot, tmp_path: Path) -> None:
    tree = write(tmp_path / "rs.yaml", "tree: rs\nroot: {sequence: [{wait: {seconds: 0.1}}]}\n")
    record = tmp_path / "rs.jsonl"
    bookbot("run", str(tree), "--quiet", "--record", str(record))
    out = tmp_path / "tick.svg"
    result = bookbot("replay", str(record), "--at", "1", "--format", "svg", "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert (
        b"<svg" in out.read_bytes() and b'fill="lightskyblue"' in out.read_bytes()
    )  # RUNNING is light sky blue
