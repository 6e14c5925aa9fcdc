"""Each skill test starts from an empty blackboard."""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
import pytest

from tests.skills.rig import Rig


@pytest.fixture(autouse=True)
def clean_blackboard() -> Iterator[None]:
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture
def rig(monkeypatch: pytest.MonkeyPatch) -> Rig:
    rig = Rig()
    rig.install(monkeypatch)
    return rig
