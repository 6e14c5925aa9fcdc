"""Grasping by geometry: where the fingertips land decides the outcome, never a dice roll."""

from __future__ import annotations

import itertools

import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import lean_of
from bookbot_bt.drivers.sim.grip import carries
from tests.sim.conftest import GraspRig, WorldFactory, run


def _gaps(rig: GraspRig, book: SimBook) -> tuple[SimBook | None, float, float]:
    """The book's left neighbour and its free space on the left and on the right, m."""
    books = rig.world.board_books(rig.shelf.id, rig.board)
    i = books.index(book)
    left_face = book.section()[:, 0].max()
    right_face = book.section()[:, 0].min()
    left = books[i - 1] if i > 0 else None
    gap_left = (left.section()[:, 0].min() if left else rig.shelf.length_m / 2) - left_face
    right = books[i + 1] if i + 1 < len(books) else None
    gap_right = right_face - (right.section()[:, 0].max() if right else -rig.shelf.length_m / 2)
    return left, float(gap_left), float(gap_right)


def _pick(rig: GraspRig, want: str) -> SimBook:
    """A target among the board's upright books for each scenario."""
    for book in rig.upright_books():
        left, gap_left, gap_right = _gaps(rig, book)
        if abs(float(book.T_shelf_book[1, 3])) > 0.3:
            continue
        if want == "free" and gap_left > 0.004 and gap_right > 0.004:
            return book
        if (
            want == "neighbour"
            and left is not None
            and abs(lean_of(left.T_shelf_book)) < 1e-9
            and left.thickness_m > 0.02
            and gap_left < 0.003
            and gap_right > 0.004
        ):
            return book
    raise AssertionError(f"no {want} target on this board")


def test_a_centred_grasp_holds_and_the_book_comes_out_with_the_hand(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    before = np.array(book.T_world_book)
    rig.attempt(book)
    truth = world.truth()
    assert rig.swing_status.done
    assert [b.id for b in truth.in_gripper] == [book.id]
    assert truth.holding and truth.grasp_clean
    assert (
        world.gripper.width() == np.float64(book.thickness_m)
        or abs(world.gripper.width() - book.thickness_m) < 1e-3
    )
    # pulled out toward the aisle by about 0.3 m, off the board, and still held
    moved = np.linalg.norm(book.T_world_book[:3, 3] - before[:3, 3])
    assert moved > 0.25
    assert book.T_shelf_book[0, 3] < -0.2
    assert truth.on_floor == ()


def test_a_fingertip_on_a_neighbour_pushes_it_and_the_grasp_fails(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "neighbour")
    left, gap_left, _ = _gaps(rig, book)
    assert left is not None
    # shift the gripper left so that the left plate lands well on the neighbour's top
    offset = gap_left + 0.006
    rig.attempt(book, offset_m=offset)
    truth = world.truth()
    assert truth.book(left.id).displacement_m > 0.002  # the neighbour was pushed
    assert book.id not in [b.id for b in truth.in_gripper]
    assert any(left.id in event for event in truth.events)


def test_a_fingertip_on_the_target_pushes_it_back_and_the_fingers_close_on_nothing(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    x_before = book.spine_x_m
    rig.attempt(book, offset_m=book.thickness_m / 2)  # the right plate lands mid-spine
    truth = world.truth()
    assert book.spine_x_m > x_before + 0.02  # slid back into the shelf
    assert truth.in_gripper == () and not truth.holding
    assert world.gripper.width() == 0.0
    assert truth.book(book.id).place == "shelf"


def test_a_grasp_at_the_fingertips_slips_out_and_the_book_stays_on_the_floor(
    make_world: WorldFactory,
) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    rig.attempt(book, depth_m=0.003)  # only 3 mm of pad on the book
    truth = world.truth()
    assert truth.book(book.id).place == "floor"
    assert truth.in_gripper == () and not truth.holding
    assert any("slipped" in event for event in truth.events)
    lying = np.array(truth.book(book.id).T_world_book)
    assert abs(lying[2, 3] - book.thickness_m / 2) < 1e-9  # on its side, on the floor
    run(world, 5.0)
    assert np.array_equal(world.truth().book(book.id).T_world_book, lying)


def test_opening_in_the_air_drops_the_book(make_world: WorldFactory) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    rig.attempt(book)
    assert world.gripper.holding()
    world.gripper.open_to(0.06)
    run(world, 2.0, world.gripper)
    assert not world.gripper.holding()
    assert world.truth().book(book.id).place == "floor"


def test_the_same_seed_gives_the_same_outcome(make_world: WorldFactory) -> None:
    outcomes = []
    for _ in range(2):
        world = make_world(seed=11, waver_mm=3.0)
        rig = GraspRig(world, "A1", 0)
        book = rig.upright_books()[3]
        rig.attempt(book, offset_m=0.002)
        truth = world.truth()
        poses = {b.id: b.T_world_book.tobytes() for b in truth.books.values()}
        outcomes.append((truth.events, poses, truth.gripper_width_m, world.arm.q.tobytes()))
    assert outcomes[0] == outcomes[1]


def test_two_books_squeezed_together_come_out_as_a_stack(make_world: WorldFactory) -> None:
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    books = world.board_books("A1", 1)
    pair = next(
        (a, b)
        for a, b in itertools.pairwise(books)
        if abs(lean_of(a.T_shelf_book)) < 1e-9
        and abs(lean_of(b.T_shelf_book)) < 1e-9
        and abs(a.section()[:, 0].min() - b.section()[:, 0].max()) < 1e-6  # touching
        and a.thickness_m + b.thickness_m < 0.06
        and abs(a.height_m - b.height_m) < 0.04
    )
    left_face = pair[0].section()[:, 0].max()
    right_face = pair[1].section()[:, 0].min()
    width = left_face - right_face
    x = max(pair[0].spine_x_m, pair[1].spine_x_m) + 0.02
    top = min(pair[0].height_m, pair[1].height_m)
    rig.attempt_at(0.5 * (left_face + right_face), x, top, width + 0.003, 0.05)
    truth = world.truth()
    assert sorted(b.id for b in truth.in_gripper) == sorted(b.id for b in pair)
    assert truth.holding and truth.grasp_clean
    assert abs(world.gripper.width() - width) < 1e-3


def test_the_grasp_carries_the_weight_and_the_inertia_together() -> None:
    # 0.4 kg in two pads of friction 0.6 at 10 N: 12 N against 3.9 N of weight...
    assert carries(0.4, 10.0, 0.6)
    # ... and against 0.4 |a + g| N: a 1 m lever turning at 1 rad/s^2 is 1 m/s^2, nothing;
    assert carries(0.4, 10.0, 0.6, np.array([1.0, 1.0, 0.0]))
    # the same hand jerked to full rate within a 5 ms step is 200 m/s^2
    assert not carries(0.4, 10.0, 0.6, np.array([0.0, 200.0, 0.0]))
    # a 4 N grip (4.8 N of friction) drops it beyond 6.9 m/s^2 sideways: |a + g| > 12
    assert carries(0.4, 4.0, 0.6, np.array([6.0, 0.0, 0.0]))
    assert not carries(0.4, 4.0, 0.6, np.array([8.0, 0.0, 0.0]))


def test_a_book_tipped_before_the_gripper_is_told_to_open_does_not_spoil_the_grasp(
    make_world: WorldFactory,
) -> None:
    """The present approach begins when the gripper is told to open, even when it already
    stands open wider (a retry after a put-back): a tip before it is not this approach's."""
    world = make_world(seed=0, waver_mm=0.0)
    rig = GraspRig(world, "A1", 1)
    book = _pick(rig, "free")
    world.gripper.open_to(world.gripper.max_opening_m)
    run(world, 3.0, world.gripper)
    book.tipped_s = world.now_s  # a finger tipped it while the open hand backed off
    run(world, 1.0)
    rig.attempt(book)
    truth = world.truth()
    assert [b.id for b in truth.in_gripper] == [book.id]
    assert truth.grasp_clean
    assert truth.on_floor == ()
