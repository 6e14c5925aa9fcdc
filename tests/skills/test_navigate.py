"""navigate: drives the route to a shelf or pose; failures carry the base's reason."""

from __future__ import annotations

from bookbot_bt.drivers.interfaces import DONE, RUNNING, failed
from bookbot_bt.skills.navigate import Navigate
from tests.skills.rig import Rig, Status, blackboard


def test_drives_to_the_shelf_stand_pose_and_records_arrival(rig: Rig) -> None:
    root = rig.tree(Navigate("nav", {"shelf": "A1"}))
    rig.base.script.next = [RUNNING, RUNNING, RUNNING]
    assert rig.tick(root) == Status.RUNNING
    command, waypoints = rig.base.script.commands[0]
    assert command == "follow_path"
    assert isinstance(waypoints, list)
    assert abs(waypoints[-1].x - 1.5) < 1e-9 and abs(waypoints[-1].y - 0.65) < 1e-9
    assert rig.tick(root) == Status.RUNNING
    assert blackboard("/nav/arrived_s") is None
    rig.base.script.queue = [RUNNING, DONE]
    assert rig.run(root) == [Status.RUNNING, Status.SUCCESS]
    assert blackboard("/nav/shelf") == "A1"
    assert blackboard("/nav/arrived_s") is not None


def test_base_failure_fails_with_its_reason(rig: Rig) -> None:
    root = rig.tree(Navigate("nav", {"pose": "home"}))
    rig.base.script.next = [RUNNING, failed("wheel stalled")]
    assert rig.run(root) == [Status.RUNNING, Status.FAILURE]
    node = root.children[0]
    assert "wheel stalled" in node.feedback_message
    assert blackboard("/nav/shelf") == ""
    assert blackboard("/nav/arrived_s") is None


def test_unknown_shelf_fails_without_driving(rig: Rig) -> None:
    root = rig.tree(Navigate("nav", {"shelf": "Z9"}))
    assert rig.tick(root) == Status.FAILURE
    assert "Z9" in root.children[0].feedback_message
    assert rig.base.script.commands == []


def test_shelf_and_pose_together_is_a_failure(rig: Rig) -> None:
    root = rig.tree(Navigate("nav", {"shelf": "A1", "pose": "home"}))
    assert rig.tick(root) == Status.FAILURE


def test_preemption_stops_the_base(rig: Rig) -> None:
    root = rig.tree(Navigate("nav", {"shelf": "A2"}))
    rig.base.script.next = [RUNNING]
    assert rig.tick(root) == Status.RUNNING
    assert rig.base.script.stopped == 0
    root.stop(Status.INVALID)
    assert rig.base.script.stopped == 1
    assert root.children[0].status == Status.INVALID
