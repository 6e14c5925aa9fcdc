"""The recoveries of fetch_book (trees/recover_*.yaml), each picked by the failure's cause."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import py_trees
import pytest
import yaml

from bookbot_bt.drivers.interfaces import failed
from bookbot_bt.loader import check_tree, load_tree
from bookbot_bt.loader.lint import lint_tree
from bookbot_bt.loader.search import project_trees_dir
from bookbot_bt.registry import load_registry
from tests.skills.rig import Rig, Status, blackboard, shelf_of

SPANS = [(110, 75), (70, 35), (15, -15), (-20, -52), (-57, -90)]
RECOVERIES = sorted(path.stem for path in project_trees_dir().glob("recover_*.yaml"))


def test_there_is_a_recovery_tree_for_each_cause() -> None:
    assert RECOVERIES == [
        "recover_put_back_wrong_book",
        "recover_recentre_after_press",
        "recover_replan_after_tipped",
        "recover_rescan_after_push",
        "recover_stop_after_drop",
    ]


@pytest.mark.parametrize("name", RECOVERIES)
def test_each_recovery_is_clean_alone_by_the_keys_it_declares(name: str, tmp_path: Path) -> None:
    registry = load_registry()
    tree = check_tree(name)
    assert tree.description and tree.blackboard, "a recovery says what it reads of its caller"
    assert "/plan/extraction" in tree.blackboard
    assert lint_tree(tree, registry) == []
    # without the declaration the same tree reads keys nothing of it writes
    document = yaml.safe_load((project_trees_dir() / f"{name}.yaml").read_text())
    del document["blackboard"]
    bare = tmp_path / f"{name}.yaml"
    bare.write_text(yaml.safe_dump(document, sort_keys=False))
    unwritten = {
        f.message.split(" reads ")[1].split(",")[0]
        for f in lint_tree(check_tree(str(bare)), registry)
    }
    assert "/plan/extraction" in unwritten and unwritten <= set(tree.blackboard)


def test_fetch_book_provides_every_key_its_recoveries_declare() -> None:
    registry = load_registry()
    tree = check_tree("fetch_book")
    assert lint_tree(tree, registry) == []
    calls = {call.tree for spec in tree.root.walk() for call in spec.calls}
    assert calls == set(RECOVERIES)


def loaded(rig: Rig, **params: object) -> py_trees.behaviour.Behaviour:
    tree = load_tree("fetch_book", {"shelf": "A1", "book": 2, **params})
    for behaviour in tree.root.iterate():
        behaviour.setup(clock=rig.clock, drivers=rig.drivers, robot=rig.planner, config=None)
    return tree.root


def named(root: py_trees.behaviour.Behaviour, name: str) -> py_trees.behaviour.Behaviour:
    return next(n for n in root.iterate() if n.name == name)


def run(
    rig: Rig,
    root: py_trees.behaviour.Behaviour,
    watched: list[str],
    hook: Callable[[], None] = lambda: None,
) -> tuple[Status, dict[str, list[Status]]]:
    """Tick to the end; the statuses each of ``watched`` ended with, in order."""
    ended: dict[str, list[Status]] = {name: [] for name in watched}
    nodes = {name: named(root, name) for name in watched}
    before = {name: Status.INVALID for name in watched}
    for _ in range(800):
        status = rig.tick(root)
        hook()
        for name, behaviour in nodes.items():
            if behaviour.status != before[name] and behaviour.status in (
                Status.SUCCESS,
                Status.FAILURE,
            ):
                ended[name].append(behaviour.status)
            before[name] = behaviour.status
        if status != Status.RUNNING:
            return status, ended
    raise AssertionError("still running")


def taking_the_book(rig: Rig, root: py_trees.behaviour.Behaviour) -> Callable[[], None]:
    grasp = named(root, "Grasp")

    def hook() -> None:
        if grasp.status == Status.SUCCESS and len(rig.books) == 5:
            del rig.books[2]  # the book came out with the hand

    return hook


BRANCHES = [
    "Stop after a drop",
    "Re-centre after a press",
    "Put the wrong book back",
    "Missed, pushed or lost",
    "Re-plan",
]


def test_a_book_that_tipped_at_a_missed_grasp_is_looked_for_and_re_planned(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contacts = [None, 0.0302]  # the first close finds nothing
    root = loaded(rig, tipped_look=True)
    take = taking_the_book(rig, root)
    grasp = named(root, "Grasp")

    def hook() -> None:
        if grasp.status == Status.FAILURE:
            rig.books[3].lean = math.radians(10.0)  # the finger tipped the right neighbour
        take()

    status, ended = run(rig, root, BRANCHES, hook)
    assert status == Status.SUCCESS
    assert ended["Missed, pushed or lost"] == [Status.SUCCESS]
    assert ended["Re-plan"] == [Status.SUCCESS]
    assert not ended["Put the wrong book back"] and not ended["Re-centre after a press"]
    assert blackboard("/fetch/attempts") == 2


def test_a_missed_grasp_with_every_book_standing_does_not_re_plan(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contacts = [None, 0.0302]
    root = loaded(rig, tipped_look=True)
    status, ended = run(
        rig, root, [*BRANCHES, "Look for a tipped book"], taking_the_book(rig, root)
    )
    assert status == Status.SUCCESS
    assert ended["Missed, pushed or lost"] == [Status.SUCCESS]
    assert ended["Look for a tipped book"] == [Status.SUCCESS]
    assert ended["Re-plan"] == []
    assert blackboard("/fetch/tipped") == 0


def test_by_default_fetch_book_does_not_look_for_tipped_books(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contacts = [None, 0.0302]
    root = loaded(rig)
    grasp = named(root, "Grasp")
    take = taking_the_book(rig, root)

    def hook() -> None:
        if grasp.status == Status.FAILURE:
            rig.books[3].lean = math.radians(10.0)
        take()

    status, ended = run(rig, root, BRANCHES, hook)
    assert status == Status.SUCCESS
    assert ended["Missed, pushed or lost"] == [Status.SUCCESS]
    assert ended["Re-plan"] == [] and blackboard("/fetch/tipped") == 0


def stalled_once(rig: Rig, **params: object) -> tuple[Status, dict[str, list[Status]], list[float]]:
    """fetch_book with the first swing-down stopped by a stall; the openings commanded."""
    rig.books = shelf_of(SPANS)
    rig.gripper.contact_m = 0.0302
    root = loaded(rig, **params)
    swing = named(root, "Swing down")
    take = taking_the_book(rig, root)
    stalls: list[object] = []

    def hook() -> None:
        if swing.status == Status.RUNNING and not stalls and rig.arm.script.current.running:
            # the arm reports a stall: a finger landed on a spine
            rig.arm.script.queue = [failed("stalled: joint j6 blocked")]
        if swing.status == Status.FAILURE and not stalls:
            stalls.append(blackboard("/fetch/cause"))
        take()

    status, ended = run(rig, root, BRANCHES, hook)
    assert stalls and stalls[0] == "stall"
    openings = [
        float(str(width)) for command, width in rig.gripper.script.commands if command == "open_to"
    ]
    return status, ended, openings


def test_a_stall_recentres_with_the_usual_opening(rig: Rig) -> None:
    status, ended, openings = stalled_once(rig)
    assert status == Status.SUCCESS
    assert ended["Re-centre after a press"] == [Status.SUCCESS]
    assert blackboard("/fetch/widen_m") == pytest.approx(0.0)
    assert len(openings) >= 2 and openings[-1] == pytest.approx(openings[0])


def test_a_stall_opens_wider_next_time_when_asked(rig: Rig) -> None:
    status, ended, openings = stalled_once(rig, press_widen_m=0.003)
    assert status == Status.SUCCESS
    assert ended["Re-centre after a press"] == [Status.SUCCESS]
    assert blackboard("/fetch/widen_m") == pytest.approx(0.003)
    assert openings[-1] == pytest.approx(openings[0] + 0.003)  # the second attempt opened wider


def test_two_books_held_are_put_back_each_attempt(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contact_m = 0.050  # always closes on two books
    root = loaded(rig)
    status, ended = run(rig, root, BRANCHES)
    assert status == Status.FAILURE
    assert ended["Put the wrong book back"] == [Status.SUCCESS] * 3
    assert ended["Stop after a drop"] == [] and ended["Re-plan"] == []
    assert blackboard("/plan/executed") == []
