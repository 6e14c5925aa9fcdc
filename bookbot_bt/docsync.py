"""Docs that cannot drift: the README's command examples and the skill reference.

``python -m bookbot_bt.docsync`` rewrites them from what the code does now; the tests run
`check()` and fail when a page differs from what this would write.

README examples are ``console`` blocks whose first line is ``$ bookbot ...``: the command is
run from the project's root and the block holds its output (stdout, then stderr). Wall-clock
figures are compared loosely, since they differ from run to run.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
TREES_DOC = ROOT / "docs" / "trees.md"
BEGIN, END = "<!-- skills:begin -->\n", "<!-- skills:end -->"
BLOCK = re.compile(r"```console\n\$ (bookbot [^\n]*)\n(.*?)```", re.S)
VOLATILE = [
    (re.compile(r"wall \d+\.\d+ s"), "wall ~ s"),
    (re.compile(r"\d+\.\d+ ms"), "~ ms"),
]


def run_example(command: str) -> str:
    """What `command` prints (stdout then stderr), run from the project's root."""
    words = shlex.split(command)
    result = subprocess.run(
        [sys.executable, "-m", "bookbot_bt.cli", *words[1:]],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    return result.stdout + result.stderr


def normalise(text: str) -> str:
    for pattern, replacement in VOLATILE:
        text = pattern.sub(replacement, text)
    return text.rstrip()


def render_readme(text: str) -> str:
    def replace(match: re.Match[str]) -> str:
        output = run_example(match.group(1)).rstrip("\n")
        return f"```console\n$ {match.group(1)}\n{output}\n```"

    return BLOCK.sub(replace, text)


def readme_differences(text: str) -> list[str]:
    """The README examples whose output is not what the command prints now."""
    stale = []
    for match in BLOCK.finditer(text):
        if normalise(run_example(match.group(1))) != normalise(match.group(2)):
            stale.append(match.group(1))
    return stale


def render_trees_doc(text: str) -> str:
    from bookbot_bt.registry import load_registry
    from bookbot_bt.skillsdoc import markdown_reference

    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    return head + BEGIN + markdown_reference(load_registry()) + END + tail


def main() -> int:
    TREES_DOC.write_text(render_trees_doc(TREES_DOC.read_text()))
    README.write_text(render_readme(README.read_text()))
    print(f"rewrote {TREES_DOC.relative_to(ROOT)} and {README.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
