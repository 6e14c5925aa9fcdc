"""The arm and gripper skills: success, each failure, and preemption, on stubs."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.interfaces import DONE, RUNNING, JointTrajectory, failed
from bookbot_bt.skills.align_hand import AlignHand
from bookbot_bt.skills.back_off import BackOff
from bookbot_bt.skills.extract import Extract
from bookbot_bt.skills.go_home import GoHome
from bookbot_bt.skills.grasp import Grasp
from bookbot_bt.skills.locate_spine import LocateSpine
from bookbot_bt.skills.open_gripper import OpenGripper
from bookbot_bt.skills.release import Release
from bookbot_bt.skills.return_book import ReturnBook
from bookbot_bt.skills.scan_shelf import ScanShelf
from bookbot_bt.skills.support.books import ShelfBook
from bookbot_bt.skills.support.planner import ArmPlan
from bookbot_bt.skills.swing_down import FREE_READINGS, SwingDown
from bookbot_bt.skills.verify_taken import VerifyTaken
from tests.skills.rig import Book, Rig, Status, blackboard, put, shelf_of
from tests.skills.stubs import ARM_JOINTS

# Five books around shelf y 0; the middle one (index 2) is 30 mm thick.
SPANS = [(110, 75), (70, 35), (15, -15), (-20, -52), (-57, -90)]


@pytest.fixture
def target(rig: Rig) -> ShelfBook:
    """A scanned shelf with book 2 as the target."""
    rig.books = shelf_of(SPANS)
    rig.base.pose = rig.base.pose.__class__(1.5, 0.65, np.pi / 2)
    root = rig.tree(ScanShelf("scan", {"shelf": "A1"}), LocateSpine("locate", {"book": 2}))
    assert rig.run(root)[-1] == Status.SUCCESS
    book = blackboard("/target/book")
    assert isinstance(book, ShelfBook) and abs(book.thickness_m - 0.030) < 1e-9
    rig.arm.script.commands.clear()
    rig.arm.q = np.zeros(6)
    return book


def follows(rig: Rig) -> list[JointTrajectory]:
    return [arg for cmd, arg in rig.arm.script.commands if isinstance(arg, JointTrajectory)]


def aligned(rig: Rig) -> None:
    assert rig.run(rig.tree(AlignHand("align", {}))) == [Status.RUNNING, Status.SUCCESS]


def down(rig: Rig) -> None:
    aligned(rig)
    assert rig.run(rig.tree(SwingDown("swing", {})))[-1] == Status.SUCCESS


# -- align_hand -----------------------------------------------------------------------


def test_align_plans_and_runs_the_approach(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    assert rig.planner.extractions == [target.pose]
    assert blackboard("/plan/executed") == ["approach"]
    assert len(follows(rig)) == 1


def test_align_without_a_target_fails(rig: Rig) -> None:
    assert rig.tick(rig.tree(AlignHand("align", {}))) == Status.FAILURE
    assert rig.arm.script.commands == []


def test_align_fails_when_planning_fails(rig: Rig, target: ShelfBook) -> None:
    rig.planner.fail = "no IK: out of reach"
    root = rig.tree(AlignHand("align", {}))
    assert rig.tick(root) == Status.FAILURE
    assert "out of reach" in root.children[0].feedback_message


def test_align_fails_with_the_arm_reason(rig: Rig, target: ShelfBook) -> None:
    rig.arm.script.next = [RUNNING, failed("j3 overload")]
    root = rig.tree(AlignHand("align", {}))
    assert rig.run(root) == [Status.RUNNING, Status.FAILURE]
    assert "j3 overload" in root.children[0].feedback_message


def test_align_preempted_stops_the_arm(rig: Rig, target: ShelfBook) -> None:
    rig.arm.script.next = [RUNNING]
    root = rig.tree(AlignHand("align", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1


# -- open_gripper -----------------------------------------------------------------


def test_open_to_thickness_plus_margin(rig: Rig, target: ShelfBook) -> None:
    root = rig.tree(OpenGripper("open", {"margin_m": 0.004}))
    assert rig.run(root) == [Status.RUNNING, Status.SUCCESS]
    assert rig.gripper.script.commands == [("open_to", pytest.approx(0.034))]
    assert blackboard("/plan/gripper_width_m") == pytest.approx(0.034)


def test_open_fails_when_the_fingers_stop_short(rig: Rig, target: ShelfBook) -> None:
    rig.gripper.script.next = [RUNNING, DONE]
    root = rig.tree(OpenGripper("open", {}))
    rig.tick(root)
    rig.gripper._goal_m = 0.020  # the fingers met something at 20 mm
    assert rig.tick(root) == Status.FAILURE
    assert "20.0 mm" in root.children[0].feedback_message


def test_open_refuses_a_book_too_thick(rig: Rig, target: ShelfBook) -> None:
    root = rig.tree(OpenGripper("open", {"max_width_m": 0.03}))
    assert rig.tick(root) == Status.FAILURE
    assert rig.gripper.script.commands == []


def test_open_preempted_stops_the_gripper(rig: Rig, target: ShelfBook) -> None:
    rig.gripper.script.next = [RUNNING]
    root = rig.tree(OpenGripper("open", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.gripper.script.stopped == 1


# -- swing_down, grasp, extract -------------------------------------------------------


def test_swing_down_runs_its_phase(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    statuses = rig.run(rig.tree(SwingDown("swing", {})))
    # a few ticks at rest first (the joints' free loads), then the swing
    assert statuses[-1] == Status.SUCCESS
    assert set(statuses[:-1]) == {Status.RUNNING}
    assert blackboard("/plan/executed") == ["approach", "swing_down"]
    assert np.allclose(follows(rig)[-1].positions[-1], 0.2)


def test_swing_down_without_a_plan_fails(rig: Rig) -> None:
    assert rig.tick(rig.tree(SwingDown("swing", {}))) == Status.FAILURE


def test_swing_down_fails_when_the_arm_does(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    rig.arm.script.next = [RUNNING, failed("finger hit a book")]
    root = rig.tree(SwingDown("swing", {}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert "finger hit a book" in root.children[0].feedback_message


def test_swing_down_stops_when_a_finger_presses_on_a_book(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    rig.arm.script.next = [RUNNING]  # the goal never fails by itself (no overload yet)
    rig.arm.loads = np.array([0.0, 0.9, 0.0, 0.0, 0.0, 0.0])  # type: ignore[attr-defined]
    # the loads alone decide (the still-joint watch off: the loads are there at rest too)
    root = rig.tree(SwingDown("swing", {"max_error_rad": 1.0, "touch_load": 0.0}))
    statuses = rig.run(root)
    assert statuses == [Status.RUNNING, Status.FAILURE]  # stopped on the second tick pressing
    assert rig.arm.script.stopped == 1
    assert blackboard("/fetch/cause") == "stall"
    assert "load 0.90" in root.children[0].feedback_message


def test_swing_down_stops_when_a_joint_falls_behind_the_plan(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    rig.arm.script.next = [RUNNING]  # the stub arm stays where it is: the plan runs away
    root = rig.tree(SwingDown("swing", {"max_error_rad": 0.01, "touch_load": 0.0}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert rig.arm.script.stopped == 1
    assert blackboard("/fetch/cause") == "stall"
    assert "behind the plan" in root.children[0].feedback_message


def test_swing_down_feels_a_press_on_a_joint_the_plan_holds_still(
    rig: Rig, target: ShelfBook
) -> None:
    """Only joint 6 swings; joint 2 starts to feel 0.15 of its torque mid-swing."""
    aligned(rig)
    q = np.array(rig.arm.joint_positions(), dtype=float)
    end = q.copy()
    end[5] += 1.0
    swing = JointTrajectory(ARM_JOINTS, np.array([0.0, 2.0]), np.stack([q, end]))
    put("/plan/extraction", ArmPlan({"swing_down": swing}, 0.03, np.eye(4)))
    rig.arm.script.next = [RUNNING]
    root = rig.tree(SwingDown("swing", {"max_error_rad": 10.0}))
    statuses = []
    for tick in range(60):
        if tick == 20:
            rig.arm.loads = np.array([0.0, 0.15, 0.0, 0.0, 0.0, 0.0])  # type: ignore[attr-defined]
        statuses.append(rig.tick(root))
        if statuses[-1] != Status.RUNNING:
            break
    assert statuses[-1] == Status.FAILURE
    assert 20 < len(statuses) <= 28  # felt within the window's readings
    assert blackboard("/fetch/cause") == "stall"
    assert "j2" in root.children[0].feedback_message
    assert rig.arm.script.stopped == 1


def test_swing_down_preempted_stops_the_arm(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    rig.arm.script.next = [RUNNING]
    root = rig.tree(SwingDown("swing", {}))
    for _ in range(FREE_READINGS + 1):  # the free loads read, then the swing started
        assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1


@pytest.mark.parametrize(
    ("contact_m", "status", "message"),
    [
        (0.0305, Status.SUCCESS, "holding"),
        (None, Status.FAILURE, "closed on nothing"),
        (0.050, Status.FAILURE, "holding 50.0 mm"),
    ],
)
def test_grasp_checks_what_it_holds(
    rig: Rig, target: ShelfBook, contact_m: float | None, status: Status, message: str
) -> None:
    rig.gripper.contact_m = contact_m
    root = rig.tree(Grasp("grasp", {"tolerance_m": 0.004}))
    assert rig.run(root) == [Status.RUNNING, status]
    assert message in root.children[0].feedback_message
    assert blackboard("/hand/grasp_width_m") == pytest.approx(contact_m or 0.0)


def test_grasp_preempted_stops_the_gripper(rig: Rig, target: ShelfBook) -> None:
    rig.gripper.script.next = [RUNNING]
    root = rig.tree(Grasp("grasp", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.gripper.script.stopped == 1


def holding(rig: Rig, width_m: float = 0.030) -> None:
    rig.gripper.hold = True
    rig.gripper.opening_m = width_m


def test_extract_pulls_lifts_and_carries(rig: Rig, target: ShelfBook) -> None:
    down(rig)
    holding(rig)
    root = rig.tree(Extract("extract", {}))
    assert rig.run(root) == [Status.RUNNING] * 3 + [Status.SUCCESS]
    assert blackboard("/plan/executed") == ["approach", "swing_down", "pull", "lift", "carry"]
    assert blackboard("/fetch/extracted_s") is not None


def test_extract_stops_the_arm_when_the_book_slips(rig: Rig, target: ShelfBook) -> None:
    down(rig)
    holding(rig)
    rig.arm.script.next = [RUNNING, RUNNING, RUNNING, DONE]
    root = rig.tree(Extract("extract", {}))
    assert rig.tick(root) == Status.RUNNING
    rig.gripper.hold = False
    assert rig.tick(root) == Status.FAILURE
    assert "slipped" in root.children[0].feedback_message
    assert rig.arm.script.stopped == 1
    assert blackboard("/fetch/extracted_s") is None


def test_extract_with_an_empty_hand_fails(rig: Rig, target: ShelfBook) -> None:
    down(rig)
    assert rig.tick(rig.tree(Extract("extract", {}))) == Status.FAILURE
    assert len(follows(rig)) == 2


def test_extract_preempted_stops_the_arm(rig: Rig, target: ShelfBook) -> None:
    down(rig)
    holding(rig)
    rig.arm.script.next = [RUNNING]
    root = rig.tree(Extract("extract", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1


# -- verify_taken -----------------------------------------------------------------


def taken(rig: Rig, target: ShelfBook) -> None:
    """The world after a clean extraction: the target is gone, the hand holds it."""
    rig.books = [b for b in rig.books if abs((b.y_left_m + b.y_right_m) / 2) > 0.005]
    holding(rig, target.thickness_m + 0.001)


def test_verify_succeeds_when_held_and_gone(rig: Rig, target: ShelfBook) -> None:
    _seen_before()
    taken(rig, target)
    looks = rig.located
    root = rig.tree(VerifyTaken("verify", {}))
    statuses = rig.run(root)
    assert statuses[-1] == Status.SUCCESS and set(statuses[:-1]) == {Status.RUNNING}
    assert rig.located == looks + 1
    assert blackboard("/fetch/verified_s") is not None


def test_verify_without_evidence_looks_again_then_fails(rig: Rig, target: ShelfBook) -> None:
    """A look after the extraction that does not find the row around the target again
    cannot weigh what left: it proves nothing, so the skill looks once more, then fails."""
    _seen_before()
    taken(rig, target)
    rig.books = []  # the look finds no books at all (perception lost the row)
    looks = rig.located
    root = rig.tree(VerifyTaken("verify", {}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert rig.located == looks + 2
    assert "no evidence" in root.children[0].feedback_message
    assert blackboard("/fetch/cause") == "unverified"
    assert blackboard("/fetch/verified_s") is None
    # switched off, the width and the empty place pass it, as before
    root = rig.tree(VerifyTaken("verify", {"require_evidence": False}))
    assert rig.run(root)[-1] == Status.SUCCESS


def test_verify_fails_when_the_book_is_still_there(rig: Rig, target: ShelfBook) -> None:
    holding(rig, target.thickness_m)  # holding something of the right width...
    rig.books[2] = Book(0.015, -0.015, spine_x_m=0.02)  # ...but the target was pushed back
    root = rig.tree(VerifyTaken("verify", {}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert "still on the shelf" in root.children[0].feedback_message
    assert blackboard("/fetch/verified_s") is None


@pytest.mark.parametrize(("hold", "width_m"), [(False, 0.0), (True, 0.045)])
def test_verify_fails_on_an_empty_or_wrong_grip_without_looking(
    rig: Rig, target: ShelfBook, hold: bool, width_m: float
) -> None:
    taken(rig, target)
    rig.gripper.hold, rig.gripper.opening_m = hold, width_m
    looks = rig.located
    root = rig.tree(VerifyTaken("verify", {}))
    assert rig.tick(root) == Status.FAILURE
    assert rig.located == looks
    assert blackboard("/fetch/verify") == root.children[0].feedback_message


def _seen_before() -> None:
    """What the close look saw around the target: the scan's books."""
    put("/target/around", tuple(blackboard("/shelf/books")))


def test_verify_fails_when_a_neighbour_came_out_with_the_target(
    rig: Rig, target: ShelfBook
) -> None:
    _seen_before()
    taken(rig, target)
    rig.books = [b for b in rig.books if not -0.053 < b.y_right_m < -0.019]  # and book 3
    unchecked = {"balance": False}
    assert rig.run(rig.tree(VerifyTaken("verify", unchecked)))[-1] == Status.SUCCESS
    # the row's thickness balance (on by default): book 3's thickness left with the target
    _seen_before()
    root = rig.tree(VerifyTaken("verify", {}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert "two books were taken" in root.children[0].feedback_message
    assert "mm of books left the row" in root.children[0].feedback_message
    # the neighbours' check on its own
    _seen_before()
    root = rig.tree(VerifyTaken("verify", {"neighbours": True, "balance": False}))
    assert rig.run(root)[-1] == Status.FAILURE
    assert "two books were taken" in root.children[0].feedback_message
    assert blackboard("/fetch/cause") == "wrong_width"


def test_verify_draws_no_stack_from_a_shelf_disturbed_around_the_gap(
    rig: Rig, target: ShelfBook
) -> None:
    _seen_before()
    taken(rig, target)
    rig.books = [b for b in rig.books if not -0.053 < b.y_right_m < -0.019]
    # the left neighbour fell into the gap: it no longer stands where it stood
    rig.books = [Book(0.05, 0.015) if b.y_left_m == 0.07 else b for b in rig.books]
    # the neighbours' check on its own (book 3's thickness is gone, which the balance sees)
    root = rig.tree(VerifyTaken("verify", {"neighbours": True, "balance": False}))
    assert rig.run(root)[-1] == Status.SUCCESS


def test_verify_preempted_stops_the_arm_and_laser(rig: Rig, target: ShelfBook) -> None:
    taken(rig, target)
    rig.arm.script.next = [RUNNING]
    root = rig.tree(VerifyTaken("verify", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1 and rig.laser.on is False


# -- release, back_off, go_home, return_book ------------------------------------------


def test_release_puts_a_pulled_book_back_before_opening(rig: Rig, target: ShelfBook) -> None:
    down(rig)
    holding(rig)
    assert rig.run(rig.tree(Extract("extract", {})))[-1] == Status.SUCCESS
    before = len(follows(rig))
    root = rig.tree(Release("release", {}))
    assert rig.run(root)[-1] == Status.SUCCESS
    back = follows(rig)[before:]
    assert len(back) == 3  # back along carry, lift, then pull
    assert np.allclose(back[-1].positions[-1], 0.2)  # where the pull began
    assert blackboard("/plan/executed") == ["approach", "swing_down"]
    assert rig.gripper.script.commands[-1] == ("open_to", pytest.approx(0.036))


def test_release_with_an_empty_hand_only_opens(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    root = rig.tree(Release("release", {}))
    assert rig.run(root) == [Status.RUNNING, Status.SUCCESS]
    assert len(follows(rig)) == 1


def test_release_preempted_stops_the_gripper(rig: Rig) -> None:
    rig.gripper.script.next = [RUNNING]
    root = rig.tree(Release("release", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.gripper.script.stopped == 1


def test_back_off_retraces_the_executed_phases(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    assert rig.run(rig.tree(SwingDown("swing", {})))[-1] == Status.SUCCESS
    root = rig.tree(BackOff("back", {}))
    assert rig.run(root) == [Status.RUNNING, Status.RUNNING, Status.SUCCESS]
    assert np.allclose(rig.arm.q, 0.0)  # back where the approach began
    assert blackboard("/plan/executed") == []


def test_back_off_part_way_starts_from_where_the_arm_stopped(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    put("/plan/executed", ["approach", "swing_down"])
    rig.arm.q = np.full(6, 0.15)  # stopped half way down
    assert rig.run(rig.tree(BackOff("back", {})))[-1] == Status.SUCCESS
    first_back = follows(rig)[1]
    assert np.allclose(first_back.positions[0], 0.15)
    assert np.allclose(first_back.positions[-1], 0.1)


def test_back_off_with_nothing_done_succeeds_at_once(rig: Rig) -> None:
    assert rig.tick(rig.tree(BackOff("back", {}))) == Status.SUCCESS
    assert rig.arm.script.commands == []


def test_back_off_fails_when_the_arm_does(rig: Rig, target: ShelfBook) -> None:
    aligned(rig)
    rig.arm.script.next = [RUNNING, failed("stall")]
    assert rig.run(rig.tree(BackOff("back", {})))[-1] == Status.FAILURE


def test_go_home_and_carry(rig: Rig) -> None:
    assert rig.run(rig.tree(GoHome("home", {}))) == [Status.RUNNING, Status.SUCCESS]
    assert np.allclose(rig.arm.q, 0.5)
    assert rig.run(rig.tree(GoHome("carry", {"pose": "carry"})))[-1] == Status.SUCCESS
    assert np.allclose(rig.arm.q, -0.5)


def test_go_home_preempted_stops_the_arm(rig: Rig) -> None:
    rig.arm.script.next = [RUNNING]
    root = rig.tree(GoHome("home", {}))
    assert rig.tick(root) == Status.RUNNING
    root.stop(Status.INVALID)
    assert rig.arm.script.stopped == 1


def rescan(rig: Rig) -> None:
    assert rig.run(rig.tree(ScanShelf("scan", {"shelf": "A1"})))[-1] == Status.SUCCESS


def test_return_book_inserts_into_the_gap_and_lets_go(rig: Rig, target: ShelfBook) -> None:
    taken(rig, target)
    rescan(rig)
    root = rig.tree(ReturnBook("return", {}))
    statuses = rig.run(root)
    assert statuses[-1] == Status.SUCCESS
    slot = rig.planner.insertions[0]
    assert abs(slot.y_left - slot.y_right - target.thickness_m - 0.001) < 1e-6  # type: ignore[attr-defined]
    assert rig.gripper.script.commands[-1][0] == "open_to"
    assert blackboard("/plan/executed") == ["approach", "lower", "insert", "swing_up", "retreat"]
    assert blackboard("/target/book") is None


def test_return_book_fails_when_the_gap_is_taken(rig: Rig, target: ShelfBook) -> None:
    holding(rig)
    rescan(rig)  # the target is still there
    root = rig.tree(ReturnBook("return", {}))
    assert rig.tick(root) == Status.FAILURE
    assert "stands where" in root.children[0].feedback_message
    assert rig.planner.insertions == []


def test_return_book_fails_when_the_gap_closed(rig: Rig, target: ShelfBook) -> None:
    taken(rig, target)
    rig.books[1] = Book(0.070, 0.008)  # the left neighbour slid into the gap
    rescan(rig)
    root = rig.tree(ReturnBook("return", {}))
    assert rig.tick(root) == Status.FAILURE
    assert "gap" in root.children[0].feedback_message


def test_align_opens_by_the_gaps_seen_beside_the_book(rig: Rig, target: ShelfBook) -> None:
    # the books seen around the target: 20 mm free on its left, 5 mm on its right
    put("/target/around", tuple(blackboard("/shelf/books")))
    assert rig.run(rig.tree(AlignHand("align", {"gap_entry": True}))) == [
        Status.RUNNING,
        Status.SUCCESS,
    ]
    # left: centred in the 20 mm gap, (20 + 6 - 1.5 - 2) / 2; right: half the 10 mm margin
    assert rig.planner.margins == [pytest.approx(0.01625, abs=1e-6)]
    assert rig.planner.extractions[-1] is target.pose  # the observation kept...
    moved = rig.planner.cameras[-1][:3, 3] - target.view.T_world_camera[:3, 3]
    assert float(np.linalg.norm(moved)) == pytest.approx(0.003125, abs=1e-6)  # ...3.1 mm left
    assert rig.run(rig.tree(AlignHand("align", {}))) == [Status.RUNNING, Status.SUCCESS]
    assert rig.planner.margins[-1] == pytest.approx(0.010)
