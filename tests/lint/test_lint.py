"""The linter: each rule finds its hazard at FILE:LINE:COLUMN with a fix, and only there."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from bookbot_bt.cli import main
from bookbot_bt.loader import available_trees, check_tree
from bookbot_bt.loader.lint import RULES, Finding, lint_tree
from bookbot_bt.registry import load_registry


def lint(tmp_path: Path, body: str, **kwargs: object) -> list[Finding]:
    path = tmp_path / "t.yaml"
    path.write_text("tree: t\nroot:\n" + textwrap.indent(textwrap.dedent(body).strip("\n"), "  "))
    return lint_tree(check_tree(str(path)), load_registry(), **kwargs)  # type: ignore[arg-type]


def where(findings: list[Finding]) -> list[tuple[str, int, int]]:
    return [(f.rule, f.pos.line, f.pos.column) for f in findings]


def test_a_node_running_across_ticks_ahead_in_a_reactive_composite(tmp_path: Path) -> None:
    findings = lint(
        tmp_path,
        """
        fallback:
          - retry: {attempts: 3, child: {failure: {}}}
          - log: {message: the lower branch}
        """,
    )
    assert where(findings) == [("reactive-running", 4, 7)]
    assert findings[0].pos.file.endswith("t.yaml")
    assert "memory: true" in findings[0].fix and "Fallback" in findings[0].fix
    text = str(findings[0])
    assert text.startswith(f"{findings[0].pos.file}:4:7: warning: retry can stay RUNNING")
    assert text.endswith("[reactive-running]\n    fix: " + findings[0].fix)


@pytest.mark.parametrize(
    "body",
    [
        # conditions first, the action last: the BT.CPP ReactiveSequence pattern
        "sequence: {memory: false, children: [{check: {key: /k, exists: false}}, {wait: {}}]}",
        # with memory, a RUNNING child is resumed, not restarted
        "fallback: {memory: true, children: [{retry: {attempts: 3, child: {failure: {}}}},"
        " {success: {}}]}",
        # a retry of an instant child that is tried once finishes in its tick
        "fallback: [{retry: {attempts: 1, child: {failure: {}}}}, {success: {}}]",
    ],
)
def test_reactive_composites_without_hazards(tmp_path: Path, body: str) -> None:
    assert lint(tmp_path, body, ignore=["unwritten-key"]) == []


def test_a_key_nobody_writes(tmp_path: Path) -> None:
    body = """
    sequence:
      - set: {key: /written, value: 1}
      - check: {key: /written, equals: 1}
      - check: {key: /typo, equals: 1}
    """
    assert where(lint(tmp_path, body)) == [("unwritten-key", 6, 7)]
    assert lint(tmp_path, body, given_keys=["/typo"]) == []
    assert lint(tmp_path, body, ignore=["unwritten-key"]) == []


def test_branches_that_can_never_run(tmp_path: Path) -> None:
    findings = lint(
        tmp_path,
        """
        sequence:
          - selector:
              - force_success: {child: {failure: {}}}
              - log: {message: "never: the one before cannot fail"}
          - invert: {child: {success: {}}}
          - log: {message: "never: the one before cannot succeed"}
          - log: {message: not reported twice}
        """,
    )
    assert where(findings) == [("unreachable", 6, 11), ("unreachable", 8, 7)]
    assert "never fails" in findings[0].message and "never succeeds" in findings[1].message


def test_timeout_shorter_than_its_child_and_retry_for_ever(tmp_path: Path) -> None:
    findings = lint(
        tmp_path,
        """
        sequence:
          - timeout:
              {seconds: 1, child: {sequence: [{wait: {seconds: 0.7}}, {wait: {seconds: 0.7}}]}}
          - retry: {attempts: -1, child: {success: {}}}
          - timeout: {seconds: 10, child: {until_success: {child: {wait: {seconds: 2}}}}}
        """,
    )
    assert where(findings) == [("timeout-too-short", 4, 7), ("retry-forever", 6, 7)]
    assert "minimum of 1.4 s" in findings[0].message


def test_rules_see_through_subtrees(tmp_path: Path) -> None:
    (tmp_path / "inner.yaml").write_text(
        "tree: inner\nroot:\n"
        "  selector: [{timeout: {seconds: 1, child: {running: {}}}}, {success: {}}]\n"
    )
    findings = lint(tmp_path, "subtree: {tree: inner}")
    assert [(f.rule, Path(f.pos.file).name, f.pos.line) for f in findings] == [
        ("reactive-running", "inner.yaml", 3)
    ]


def test_validate_warns_and_strict_fails(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "hazard.yaml"
    path.write_text(
        "tree: hazard\nroot:\n"
        "  fallback: [{timeout: {seconds: 1, child: {running: {}}}}, {success: {}}]\n"
    )
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr()
    assert "1 warning" in out.out
    assert f"{path}:3:15: warning:" in out.err and "[reactive-running]" in out.err
    assert "    fix: give that fallback `memory: true`" in out.err
    assert main(["validate", "--strict", str(path)]) == 2
    assert "have warnings (--strict)" in capsys.readouterr().err
    assert main(["validate", "--strict", "--ignore", "reactive-running", str(path)]) == 0
    assert main(["validate", "--ignore", "no-such-rule", str(path)]) == 2


def test_every_shipped_tree_is_lint_clean() -> None:
    registry = load_registry()
    for name in available_trees():
        assert lint_tree(check_tree(name), registry) == [], name


def test_every_rule_is_documented() -> None:
    doc = (Path(__file__).resolve().parents[2] / "docs" / "trees.md").read_text()
    for rule in RULES:
        assert f"`{rule}`" in doc, rule
