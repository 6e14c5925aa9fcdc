"""The docs cannot drift: README examples and the skill reference match the code."""

from __future__ import annotations

from bookbot_bt import docsync


def test_skill_reference_matches_the_registry() -> None:
    text = docsync.TREES_DOC.read_text()
    assert docsync.render_trees_doc(text) == text, "run: python -m bookbot_bt.docsync"


def test_readme_examples_print_what_they_show() -> None:
    text = docsync.README.read_text()
    assert docsync.BLOCK.search(text), "the README has no command examples"
    assert docsync.readme_differences(text) == [], "run: python -m bookbot_bt.docsync"


def test_every_node_kind_is_documented() -> None:
    from bookbot_bt.loader import NODE_KINDS

    text = docsync.TREES_DOC.read_text()
    for kind in NODE_KINDS:
        assert f"`{kind}`" in text, kind
