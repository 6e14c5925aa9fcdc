"""docs/skills.md holds the reference of every robot skill as the registry declares it.

Run with ``BOOKBOT_UPDATE_DOCS=1`` to rewrite the generated part after changing a spec.
"""

from __future__ import annotations

import os
from pathlib import Path

from bookbot_bt.registry import load_registry
from bookbot_bt.skills.spec import SkillSpec

DOC = Path(__file__).resolve().parents[2] / "docs" / "skills.md"
BEGIN = "<!-- reference: generated from the registry by tests/skills/test_docs.py -->"
END = "<!-- end of reference -->"


def render(spec: SkillSpec) -> str:
    lines = [f"### `{spec.name}`", "", spec.description, ""]
    if spec.params:
        lines += [
            "| parameter | type | default | unit | range | description |",
            "|---|---|---|---|---|---|",
        ]
        for name, param in spec.params.items():
            default = "required" if param.required else f"`{param.default!r}`"
            if param.choices:
                allowed = " / ".join(param.choices)
            elif param.low is not None or param.high is not None:
                low = "" if param.low is None else f"{param.low:g}"
                high = "" if param.high is None else f"{param.high:g}"
                allowed = f"{low} .. {high}"
            else:
                allowed = ""
            row = [f"`{name}`", param.type_name, default, param.unit, allowed, param.description]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    for title, keys in (("reads", spec.reads), ("writes", spec.writes)):
        if keys:
            lines.append(
                f"{title.capitalize()}: " + "; ".join(f"`{k}` {v}" for k, v in keys.items()) + "."
            )
            lines.append("")
    return "\n".join(lines)


def reference() -> str:
    registry = load_registry()
    specs = [
        registry.spec(name)
        for name in registry
        if not registry.skill_class(name).__module__.startswith("bookbot_bt.skills.builtin")
    ]
    return "\n".join(render(spec) for spec in specs)


def test_the_skill_reference_matches_the_registry() -> None:
    text = DOC.read_text()
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    expected = f"{head}{BEGIN}\n\n{reference()}\n{END}{tail}"
    if os.environ.get("BOOKBOT_UPDATE_DOCS"):
        DOC.write_text(expected)
    assert text == expected, "docs/skills.md is stale: run with BOOKBOT_UPDATE_DOCS=1"
