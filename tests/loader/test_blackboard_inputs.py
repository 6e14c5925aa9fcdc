"""A tree's `blackboard:` keys: given when linted alone, checked at each `subtree` call."""

from __future__ import annotations

import json

import pytest

from bookbot_bt.cli import main
from bookbot_bt.loader import TreeLoadError, check_tree, load_tree
from bookbot_bt.loader.lint import Finding, lint_tree
from bookbot_bt.registry import load_registry
from tests.loader.conftest import TreeWriter

#: A subtree reading a key its caller writes, and declaring it.
RECOVERY = """
tree: recovery
description: reads what the caller left
blackboard:
  /fetch/cause: {type: str, description: why the attempt failed}
root:
  sequence:
    - check: {name: A stall, key: /fetch/cause, equals: stall}
    - log: {message: recovering}
"""


def lint(path: object) -> list[Finding]:
    return lint_tree(check_tree(str(path)), load_registry())


def rules(findings: list[Finding]) -> list[tuple[str, str, int, int]]:
    return [(f.rule, f.pos.file.rsplit("/", 1)[-1], f.pos.line, f.pos.column) for f in findings]


def test_a_subtree_reading_a_declared_key_is_clean_alone(write_tree: TreeWriter) -> None:
    path = write_tree("recovery", RECOVERY)
    tree = check_tree(str(path))
    entry = tree.blackboard["/fetch/cause"]
    assert (entry.type_name, entry.description) == ("str", "why the attempt failed")
    assert (entry.pos.line, entry.pos.column) == (4, 3)
    assert lint(path) == []


def test_without_the_declaration_the_read_is_unwritten(write_tree: TreeWriter) -> None:
    text = RECOVERY.replace(
        "blackboard:\n  /fetch/cause: {type: str, description: why the attempt failed}\n", ""
    )
    path = write_tree("recovery", text)
    assert rules(lint(path)) == [("unwritten-key", "recovery.yaml", 5, 7)]


def test_a_caller_that_writes_the_key_is_clean(write_tree: TreeWriter) -> None:
    write_tree("recovery", RECOVERY)
    caller = write_tree(
        "caller",
        """
        tree: caller
        root:
          sequence:
            - set: {key: /fetch/cause, value: stall}
            - subtree: {tree: recovery}
        """,
    )
    assert lint(caller) == []
    assert load_tree(str(caller)).root is not None


def test_a_caller_that_never_writes_the_key_is_warned_at_the_call(
    write_tree: TreeWriter,
) -> None:
    write_tree("recovery", RECOVERY)
    caller = write_tree(
        "caller",
        """
        tree: caller
        root:
          sequence:
            - set: {key: /fetch/other, value: stall}
            - subtree: {tree: recovery}
        """,
    )
    findings = lint(caller)
    assert rules(findings) == [("unwritten-key", "caller.yaml", 5, 7)]
    assert "subtree recovery reads /fetch/cause" in findings[0].message
    assert "/fetch/cause" in findings[0].fix
    # told once, at the call: not again at the check inside the subtree's file


def test_a_key_the_subtree_writes_itself_does_not_count(write_tree: TreeWriter) -> None:
    write_tree(
        "recovery",
        RECOVERY.replace("- log: {message: recovering}", "- set: {key: /fetch/cause, value: ''}"),
    )
    caller = write_tree("caller", "tree: caller\nroot: {subtree: {tree: recovery}}\n")
    assert rules(lint(caller)) == [("unwritten-key", "caller.yaml", 2, 8)]


def test_remap_moves_the_declared_key(write_tree: TreeWriter) -> None:
    write_tree("recovery", RECOVERY)
    caller = write_tree(
        "caller",
        """
        tree: caller
        root:
          sequence:
            - set: {key: /left/cause, value: stall}
            - subtree: {tree: recovery, remap: {/fetch: /left}}
            - subtree: {tree: recovery, remap: {/fetch/cause: /right/cause}}
        """,
    )
    findings = lint(caller)
    assert rules(findings) == [("unwritten-key", "caller.yaml", 6, 7)]
    assert "/fetch/cause (remapped to /right/cause)" in findings[0].message
    tree = load_tree(str(caller))
    checks = [node for node in tree.nodes if node.spec.kind == "check"]
    assert [node.spec.remap for node in checks] == [
        {"/fetch/cause": "/left/cause"},
        {"/fetch/cause": "/right/cause"},
    ]


def test_a_remap_of_only_a_declared_key_is_accepted(write_tree: TreeWriter) -> None:
    write_tree(
        "reader",
        """
        tree: reader
        blackboard:
          /in/value: {description: a value the caller leaves}
        root: {log: {message: nothing reads it here}}
        """,
    )
    caller = write_tree(
        "caller",
        """
        tree: caller
        root:
          sequence:
            - set: {key: /mine, value: 1}
            - subtree: {tree: reader, remap: {/in/value: /mine}}
        """,
    )
    assert lint(caller) == []


def test_nested_subtrees_are_told_at_the_outermost_call(write_tree: TreeWriter) -> None:
    write_tree("recovery", RECOVERY)
    write_tree(
        "middle",
        """
        tree: middle
        blackboard:
          /fetch/cause: {type: str, description: passed on to the recovery}
        root: {subtree: {tree: recovery}}
        """,
    )
    middle_alone = lint(
        write_tree("middle_alone", "tree: middle_alone\nroot: {subtree: {tree: recovery}}\n")
    )
    assert rules(middle_alone) == [("unwritten-key", "middle_alone.yaml", 2, 8)]
    caller = write_tree("caller", "tree: caller\nroot: {subtree: {tree: middle}}\n")
    assert rules(lint(caller)) == [("unwritten-key", "caller.yaml", 2, 8)]
    assert lint(caller.with_name("middle.yaml")) == []


def test_the_declared_type_is_checked(write_tree: TreeWriter) -> None:
    write_tree("recovery", RECOVERY)
    caller = write_tree(
        "caller",
        """
        tree: caller
        root:
          sequence:
            - set: {key: /fetch/cause, value: 3}
            - subtree: {tree: recovery}
        """,
    )
    assert rules(lint(caller)) == [("key-type", "caller.yaml", 5, 7)]
    wrong = write_tree(
        "wrong", RECOVERY.replace("equals: stall", "equals: 2").replace("recovery", "wrong")
    )
    with pytest.raises(TreeLoadError) as error:
        check_tree(str(wrong))
    assert "check-type" in str(error.value) and "wrong.yaml:7:7" in str(error.value)


@pytest.mark.parametrize(
    ("declaration", "where", "words"),
    [
        ("  fetch/cause: {description: x}", "3:3", "must be absolute"),
        ("  /fetch/cause: {type: string, description: x}", "3:24", "type must be one of"),
        ("  /fetch/cause: {type: str}", "3:17", "`description` must say"),
        (
            "  /fetch/cause: {type: str, description: x, default: a}",
            "3:45",
            "unknown field 'default'",
        ),
        ("  /fetch/cause: why", "3:17", "expected {type: ..., description: ...}"),
    ],
)
def test_a_bad_declaration_is_an_error_with_its_position(
    write_tree: TreeWriter, declaration: str, where: str, words: str
) -> None:
    path = write_tree("bad", f"tree: bad\nblackboard:\n{declaration}\nroot: {{success: {{}}}}\n")
    with pytest.raises(TreeLoadError) as error:
        check_tree(str(path))
    assert f"bad.yaml:{where}: blackboard key" in str(error.value)
    assert words in str(error.value)


def test_blackboard_that_is_no_mapping_is_an_error(write_tree: TreeWriter) -> None:
    path = write_tree("bad", "tree: bad\nblackboard: [/a]\nroot: {success: {}}\n")
    with pytest.raises(TreeLoadError, match=r"bad.yaml:2:13: `blackboard` must be a mapping"):
        check_tree(str(path))


def test_validate_and_show_know_the_key(
    write_tree: TreeWriter, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_tree("recovery", RECOVERY)
    caller = write_tree("caller", "tree: caller\nroot: {subtree: {tree: recovery}}\n")
    assert main(["validate", str(path), "--strict"]) == 0
    assert main(["validate", str(caller)]) == 0
    err = capsys.readouterr().err
    assert "caller.yaml:2:8: warning: subtree recovery reads /fetch/cause" in err
    assert main(["validate", str(caller), "--strict"]) == 2
    capsys.readouterr()
    assert main(["show", str(path), "--blackboard"]) == 0
    out = capsys.readouterr().out
    assert "Given by the caller:" in out and "/fetch/cause (str): why the attempt failed" in out


def test_the_schema_knows_the_key(capsys: pytest.CaptureFixture[str]) -> None:
    import jsonschema

    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    validator = jsonschema.Draft202012Validator(schema)
    good = {
        "tree": "t",
        "blackboard": {"/fetch/cause": {"type": "str", "description": "why"}},
        "root": {"success": None},
    }
    assert list(validator.iter_errors(good)) == []
    for bad in (
        {"fetch/cause": {"description": "why"}},
        {"/fetch/cause": {"type": "string", "description": "why"}},
        {"/fetch/cause": {"type": "str"}},
    ):
        assert list(validator.iter_errors({**good, "blackboard": bad}))
