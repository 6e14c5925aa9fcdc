"""The fetch_book tree file on stubs: a failed attempt is recovered and retried."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import py_trees

from bookbot_bt.loader import LoadedTree, load_tree
from bookbot_bt.skills.scan_shelf import ScanShelf
from tests.skills.rig import Rig, Status, blackboard, shelf_of

SPANS = [(110, 75), (70, 35), (15, -15), (-20, -52), (-57, -90)]


def loaded(rig: Rig, **params: object) -> LoadedTree:
    tree = load_tree("fetch_book", {"shelf": "A1", "book": 2, **params})
    for node in tree.root.iterate():
        node.setup(clock=rig.clock, drivers=rig.drivers, robot=rig.planner, config=None)
    return tree


def node(tree: LoadedTree, name: str) -> py_trees.behaviour.Behaviour:
    return next(n for n in tree.root.iterate() if n.name == name)


def run(rig: Rig, tree: LoadedTree, hook: Callable[[], None], limit: int = 500) -> Status:
    for _ in range(limit):
        status = rig.tick(tree.root)
        hook()
        if status != Status.RUNNING:
            return status
    raise AssertionError("still running")


def test_a_missed_grasp_is_recovered_and_the_second_attempt_succeeds(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contacts = [None, 0.0302]  # the first close finds nothing
    tree = loaded(rig)
    grasp = node(tree, "Grasp")
    seen: list[Status] = []

    def hook() -> None:
        seen.append(grasp.status)
        if grasp.status == Status.SUCCESS and len(rig.books) == 5:
            del rig.books[2]  # the book came out with the hand

    assert run(rig, tree, hook) == Status.SUCCESS
    assert Status.FAILURE in seen
    # open, close on nothing, release, open again, close on the book.
    gripper = [command for command, _ in rig.gripper.script.commands]
    assert gripper == ["open_to", "grasp", "open_to", "open_to", "grasp"]
    assert blackboard("/fetch/attempts") == 2
    assert blackboard("/fetch/verified_s") > blackboard("/nav/arrived_s")
    assert blackboard("/nav/desk_arrived_s") > blackboard("/fetch/verified_s")
    # The recovery retraced the swing down and the approach before the second scan.
    backs = [c for c, arg in rig.arm.script.commands if c == "follow"]
    assert len(backs) >= 2 + 2 + 4


def test_three_failed_attempts_fail_the_tree_with_the_hand_clear(rig: Rig) -> None:
    rig.books = shelf_of(SPANS)
    rig.gripper.contact_m = 0.050  # always closes on two books
    tree = loaded(rig)

    assert run(rig, tree, lambda: None) == Status.FAILURE
    assert blackboard("/fetch/attempts") == 3
    assert blackboard("/fetch/verified_s") is None
    assert blackboard("/plan/executed") == []  # every attempt was backed out of
    assert rig.gripper.script.commands[-1][0] == "open_to"
    assert np.allclose(rig.arm.q[1], 0.25)  # at the last look (close_look), not in the shelf
    assert blackboard("/fetch/cause") == "wrong_width"  # two books held, each time


def _scans_run(rig: Rig, **params: object) -> list[str]:
    rig.books = shelf_of(SPANS)
    tree = loaded(rig, attempts=1, **params)
    scans = [n for n in tree.root.iterate() if n.name in ("Scan", "Close scan", "Wide scan")]
    ran: list[str] = []

    def hook() -> None:
        for scan in scans:
            if scan.status == Status.RUNNING and scan.name not in ran:
                ran.append(scan.name)

    run(rig, tree, hook, limit=400)
    return ran


def test_a_catalogue_fetch_scans_closer_and_a_fetch_by_index_from_the_one_view(
    rig: Rig,
) -> None:
    """By a catalogue entry the first scan is three views from 0.25 m (the row's
    neighbours seen brightly); by index the one 0.32 m view a user counts on is kept."""
    tree = loaded(rig)
    close, one = node(tree, "Close scan"), node(tree, "Scan")
    assert isinstance(close, ScanShelf) and isinstance(one, ScanShelf)
    assert (close.params["views"], close.params["distance_m"]) == (3, 0.25)
    assert (one.params["views"], one.params["distance_m"]) == (1, 0.32)
    assert _scans_run(rig)[0] == "Scan"


def test_a_catalogue_fetch_starts_with_the_close_scan(rig: Rig) -> None:
    ran = _scans_run(rig, by="position", position_m=0.0, thickness_m=0.03)
    assert ran[0] == "Close scan" and "Scan" not in ran
