"""The extraction plan: phases, velocity limits, the swing-down entry, clearances, refusals."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from bookbot_bt.kinematics import (
    TARGET_BOOK,
    CollisionChecker,
    CollisionError,
    ExtractionPlan,
    PlanningError,
    Robot,
    ShelfModel,
    book_box,
    book_target,
    feature_box,
    plan_extraction,
    plan_return,
)
from tests.kinematics.conftest import Scene, feature, make_scene

PHASES = ("approach", "open", "swing_down", "grasp", "pull", "lift", "carry")
MARGIN_M = 0.004


@pytest.fixture(scope="module")
def plan(robot: Robot, scene: Scene) -> ExtractionPlan:
    return plan_extraction(
        robot, scene.scan.q, scene.book, scene.scan.T_world_camera, scene.shelf, margin_m=MARGIN_M
    )


def test_phases_in_order_and_continuous(robot: Robot, scene: Scene, plan: ExtractionPlan) -> None:
    assert plan.names == PHASES
    assert np.array_equal(plan.phases[0].q_start, scene.scan.q)
    for before, after in zip(plan.phases, plan.phases[1:], strict=False):
        assert np.allclose(before.q_end, after.q_start)
    assert plan.phase("open").gripper_width_m == pytest.approx(0.03 + MARGIN_M)
    grasp_width = plan.phase("grasp").gripper_width_m
    assert grasp_width is not None and grasp_width < 0.03
    assert plan.phase("open").trajectory is None
    with pytest.raises(KeyError, match="phases: approach"):
        plan.phase("dance")


def test_trajectories_within_velocity_limits(robot: Robot, plan: ExtractionPlan) -> None:
    for phase in plan.phases:
        if phase.trajectory is None:
            continue
        assert phase.trajectory.joint_names == robot.arm_joint_names
        assert np.all(phase.trajectory.max_speeds() <= robot.velocity_limits + 1e-9)
        assert phase.trajectory.times_s[0] == 0.0
        for q in phase.waypoints:
            assert robot.within_limits(q)


def test_base_stays_where_it_is(robot: Robot, scene: Scene, plan: ExtractionPlan) -> None:
    base = robot.split(scene.scan.q).base
    for phase in plan.phases:
        for q in phase.waypoints:
            assert robot.split(q).base == base


def test_hand_in_front_of_the_book_at_its_lean(
    robot: Robot, scene: Scene, plan: ExtractionPlan
) -> None:
    q = plan.phase("approach").q_end
    hand = robot.fk(q, "hand")
    T_book = plan.book.T_world_book
    normal = T_book.rotation[:, 1]  # the book's side normal, at its lean
    # The hand's y axis (its z, the swing axis, once the wrist turns) is along the normal
    # within a few degrees (the turn itself puts it exactly there, see below); its x
    # faces the shelf.
    assert abs(float(hand.rotation[:, 1] @ normal)) > np.cos(np.radians(5.0))
    turned = [robot.fk(q, "hand") for q in plan.phase("swing_down").waypoints]
    assert max(float(T.rotation[:, 2] @ normal) for T in turned) == pytest.approx(1.0, abs=1e-6)
    shelf_x = pin.SE3(scene.T_world_shelf).rotation[:, 0]
    assert float(hand.rotation[:, 0] @ shelf_x) > np.cos(np.radians(35.0))
    assert T_book.actInv(hand.translation)[0] < -0.05  # in front of the spines


def test_swing_down_turns_the_wrist_then_swings_by_joint_6_alone(
    robot: Robot, plan: ExtractionPlan
) -> None:
    swing = plan.phase("swing_down")
    normal = plan.book.T_world_book.rotation[:, 1]
    hands = [robot.fk(q, "hand") for q in swing.waypoints]
    # The turn ends where the swing axis (the hand's z) lies along the book's normal.
    turned = next(k for k, T in enumerate(hands) if float(T.rotation[:, 2] @ normal) > 1 - 1e-6)
    turn = pin.log3(hands[0].rotation.T @ hands[turned].rotation)
    assert np.linalg.norm(turn) == pytest.approx(np.pi / 2, abs=np.radians(5.0))
    assert abs(turn[0]) > 0.99 * np.linalg.norm(turn)  # about the approach axis
    last, before = swing.waypoints[-1], swing.waypoints[-2]
    moved = np.flatnonzero(np.abs(last - before) > 1e-12)
    assert [robot.joint_names[i] for i in moved] == ["j6"]


def test_fingertips_enter_on_an_inclined_path(
    robot: Robot, scene: Scene, plan: ExtractionPlan
) -> None:
    """Fig. 13b: the tips cross the spine plane moving forward and down, from above."""
    swing = plan.phase("swing_down")
    start, end = swing.waypoints[-2], swing.waypoints[-1]
    T_book = plan.book.T_world_book
    tips = []
    for s in np.linspace(0.0, 1.0, 200):
        tip = robot.fk(start + (end - start) * s, "finger_left_tip").translation
        tips.append(T_book.actInv(tip))
    tips_b = np.array(tips)
    crossing = int(np.argmax(tips_b[:, 0] > 0.0))
    assert crossing > 0
    step = tips_b[crossing] - tips_b[crossing - 1]
    assert step[0] > 0 and step[2] < 0  # forward and down
    angle = np.degrees(np.arctan2(-step[2], step[0]))
    assert 20.0 < angle < 80.0  # inclined, neither pushed straight in nor dropped
    assert tips_b[crossing, 2] > tips_b[-1, 2] + 0.02  # entered above the grasp height
    assert tips_b[-1, 0] == pytest.approx(0.06, abs=1e-4)  # insert_m past the spine


def test_fingers_pass_between_the_books_with_the_planned_clearance(
    robot: Robot, scene: Scene, plan: ExtractionPlan
) -> None:
    target_box = book_box(plan.book, TARGET_BOOK)
    checker = CollisionChecker(robot, scene.shelf.with_boxes([target_box]))
    swing = plan.phase("swing_down")
    start, end = swing.waypoints[-2], swing.waypoints[-1]
    thickness = robot.finger_geometry.thickness_m
    for s in np.linspace(0.0, 1.0, 25):
        q = start + (end - start) * s
        for finger, neighbour in (
            ("finger_left_link", "left_book"),
            ("finger_right_link", "right_book"),
        ):
            to_target = checker.distance(q, finger, TARGET_BOOK)
            to_neighbour = checker.distance(q, finger, neighbour)
            assert to_target >= MARGIN_M / 2 - 2e-4
            if to_neighbour < 0.05:  # beside the neighbour, not above it
                assert to_neighbour >= scene.gap_m - MARGIN_M / 2 - thickness - 2e-4
    q = end
    assert checker.distance(q, "finger_left_link", TARGET_BOOK) == pytest.approx(
        MARGIN_M / 2, abs=2e-4
    )
    assert checker.distance(q, "finger_right_link", TARGET_BOOK) == pytest.approx(
        MARGIN_M / 2, abs=2e-4
    )


def test_pull_runs_along_the_shelf_normal(robot: Robot, scene: Scene, plan: ExtractionPlan) -> None:
    pull = plan.phase("pull")
    T_shelf = pin.SE3(scene.T_world_shelf)
    points = np.array([T_shelf.actInv(robot.fk(q, "gripper").translation) for q in pull.waypoints])
    assert points[0, 0] - points[-1, 0] == pytest.approx(0.25, abs=1e-4)
    assert np.ptp(points[:, 1]) < 1e-4 and np.ptp(points[:, 2]) < 1e-4
    rotations = [robot.fk(q, "gripper").rotation for q in pull.waypoints]
    for R in rotations:
        assert np.allclose(R, rotations[0], atol=1e-4)  # the book is not tilted


def test_neighbour_in_the_way_is_named(robot: Robot) -> None:
    scene = make_scene(robot, gap_m=0.001)  # the neighbours press against the target
    with pytest.raises(CollisionError) as info:
        plan_extraction(robot, scene.scan.q, scene.book, scene.scan.T_world_camera, scene.shelf)
    error = info.value
    assert error.phase == "swing_down"
    assert (error.link, error.obstacle) in (
        ("finger_left_link", "left_book"),
        ("finger_right_link", "right_book"),
    )
    assert error.link in str(error) and error.obstacle in str(error)


def test_box_of_the_target_given_by_the_caller_is_dropped(robot: Robot, scene: Scene) -> None:
    own = feature_box(robot, scene.book, scene.scan.T_world_camera, scene.T_world_shelf, "book_7")
    shelf = scene.shelf.with_boxes([own])
    with pytest.raises(CollisionError, match="book_7"):
        plan_extraction(robot, scene.scan.q, scene.book, scene.scan.T_world_camera, shelf)
    plan = plan_extraction(
        robot, scene.scan.q, scene.book, scene.scan.T_world_camera, shelf, target_name="book_7"
    )
    assert plan.names == PHASES


def test_too_thick_a_book_is_refused(robot: Robot, scene: Scene) -> None:
    with pytest.raises(PlanningError, match="exceeds the gripper"):
        plan_extraction(
            robot, scene.scan.q, feature(0.0, 0.068), scene.scan.T_world_camera, scene.shelf
        )


def test_book_target_from_the_feature(robot: Robot, scene: Scene) -> None:
    target = book_target(robot, scene.book, scene.scan.T_world_camera, scene.T_world_shelf)
    assert target.lean_rad == pytest.approx(scene.book.lean, abs=1e-6)
    assert target.thickness_m == scene.book.thickness
    T_sb = pin.SE3(scene.T_world_shelf).actInv(target.T_world_book)
    # The book's own up axis leans toward +y for a positive lean (SENSOR.md).
    assert T_sb.rotation[1, 2] == pytest.approx(np.sin(scene.book.lean), abs=1e-9)
    # The laser plane z = -D + x tan L at the spine, seen from the camera 0.12 m up.
    expected = 0.12 - 0.10 + 0.25 * np.tan(np.radians(20.0))
    assert target.height_above_board_m == pytest.approx(expected, abs=1e-4)


def test_return_plan_reverses_the_extraction(
    robot: Robot, scene: Scene, plan: ExtractionPlan
) -> None:
    back = plan_return(robot, plan.q_end, scene.book, scene.scan.T_world_camera, scene.shelf)
    assert back.names == ("approach", "lower", "insert", "release", "swing_up", "retreat")
    insert_end = robot.fk(back.phase("insert").q_end, "gripper")
    assert pin.log6(insert_end.actInv(plan.T_world_grasp)).vector == pytest.approx(
        np.zeros(6), abs=1e-4
    )
    swing = back.phase("swing_up")
    moved = np.flatnonzero(np.abs(swing.waypoints[1] - swing.waypoints[0]) > 1e-12)
    assert [robot.joint_names[i] for i in moved] == ["j6"]
    for phase in back.phases:
        if phase.trajectory is not None:
            assert np.all(phase.trajectory.max_speeds() <= robot.velocity_limits + 1e-9)


def test_arm_folded_into_the_base_is_a_self_collision(robot: Robot, scene: Scene) -> None:
    checker = CollisionChecker(robot, scene.shelf)
    assert checker.first_collision(robot.home()) is None
    # Shoulder pitched down, elbow folded back: the hand ends inside the base's body.
    folded = robot.configuration((0.0, 0.0, 0.0), (0.0, 1.2, 2.4, 0.0, 0.0, 0.0))
    hit = checker.first_collision(folded)
    assert hit is not None
    assert hit[1] in ("base_link", "riser_link")


def test_a_neighbour_leaning_over_the_gap_is_passed_lower_down(robot: Robot, scene: Scene) -> None:
    """The right neighbour stands 7 cm off at the board and leans over the target's top."""
    board = ShelfModel.board(scene.T_world_shelf, clearance_m=0.34)
    book = feature(0.02, 0.03, 0.0)
    laser_z = 0.12 - 0.10 + 0.25 * np.tan(np.radians(20.0))
    lean, thickness = 0.38, 0.045
    bottom_left = 0.02 - 0.015 - 0.07
    centre = bottom_left + laser_z * np.tan(lean) - thickness / (2 * np.cos(lean))
    leaning = feature(centre, thickness, lean)
    camera = scene.scan.T_world_camera
    shelf = board.with_boxes(
        [feature_box(robot, leaning, camera, scene.T_world_shelf, "right_book")]
    )
    with pytest.raises(CollisionError) as info:
        plan_extraction(robot, scene.scan.q, book, camera, shelf, grasp_heights_m=(None,))
    assert (info.value.link, info.value.obstacle) == ("finger_right_link", "right_book")
    plan = plan_extraction(robot, scene.scan.q, book, camera, shelf)
    assert plan.grasp_height_m == pytest.approx(0.06)
    grasp = pin.SE3(scene.T_world_shelf).actInv(robot.fk(plan.phase("grasp").q_end, "gripper"))
    assert grasp.translation[2] == pytest.approx(0.06, abs=1e-4)
    # Put back as it is held: the insertion ends where the grasp was.
    back = plan_return(robot, plan.q_end, book, camera, board, grasp_height_m=plan.grasp_height_m)
    end = robot.fk(back.phase("insert").q_end, "gripper")
    assert pin.log6(end.actInv(plan.T_world_grasp)).vector == pytest.approx(np.zeros(6), abs=1e-4)
