"""What pushing a book takes: the force on the finger, and the servos' loads it shows in."""

from __future__ import annotations

import numpy as np
import pytest

from bookbot_bt.drivers.sim import SimWorld
from bookbot_bt.drivers.sim.reaction import (
    GRAVITY,
    Reaction,
    back_press_n,
    joint_torques,
    push_force_shelf,
)
from bookbot_bt.kinematics import Robot
from tests.sim.conftest import GraspRig, WorldFactory
from tests.sim.test_grasp import _pick


def test_dragging_a_book_back_takes_pressing_on_its_top(make_world: WorldFactory) -> None:
    """The pad's friction on the top must beat the board's under the book: N = mu_b m g /
    (mu_f - mu_b); a pad that slips first can never drag it."""
    book = make_world(seed=0).board_books("A1", 1)[0]
    weight = book.mass_kg * GRAVITY
    press = back_press_n(book, friction=0.6, board_friction=0.4)
    assert press == pytest.approx(2.0 * weight)
    force = push_force_shelf("back", 0.001, book, board_friction=0.4, friction=0.6)
    assert force[2] == pytest.approx(press)  # the top pushes the finger up
    assert force[0] == pytest.approx(-0.4 * (weight + press))  # and out of the shelf
    assert back_press_n(book, friction=0.3, board_friction=0.4) == float("inf")
    aside = push_force_shelf("aside", -0.001, book, board_friction=0.4, friction=0.6, chain_n=2.0)
    assert aside[1] == pytest.approx(2.0) and aside[0] == aside[2] == 0.0


def test_joint_torques_are_the_jacobian_transpose_at_the_contact(robot: Robot) -> None:
    """Work balance: a small joint motion dq moves the contact point by J_p dq, and the
    torques do the work the force does (tau . dq = -F . dp)."""
    q = robot.home()
    point = np.asarray(robot.fk(q, "finger_left_link").translation) + np.array([0.01, 0.0, 0.03])
    force = np.array([1.0, -2.0, 5.0])
    tau = joint_torques(robot, q, [Reaction("finger_left", point, force)])
    arm = list(robot.arm_indices)
    offset = np.asarray(robot.fk(q, "finger_left_link").inverse().act(point))
    for j in range(len(arm)):
        dq = np.zeros(robot.model.nq)
        dq[arm[j]] = 1e-6
        moved = np.asarray(robot.fk(q + dq, "finger_left_link").act(offset))
        dp = moved - point
        assert tau[j] * 1e-6 == pytest.approx(-float(force @ dp), abs=1e-9)


def test_a_finger_landing_on_a_top_shows_in_the_loads_a_wedge_does_not(
    make_world: WorldFactory,
) -> None:
    """Landing mid-spine drags the book back: the still joints read several hundredths of
    their rated torque (noise off here); sliding into free gaps reads nothing."""

    def contact_loads(offset_mm: float) -> float:
        world: SimWorld = make_world(seed=0, waver_mm=0.0, load_noise=0.0)
        rig = GraspRig(world, "A1", 1)
        book = _pick(rig, "free")
        seen: list[float] = []
        track = world.arm._track_load

        def tracked(t_s: float, dt_s: float) -> None:
            track(t_s, dt_s)
            seen.append(float(np.max(np.abs(world.arm.contact_n_m / world.arm.effort_n_m))))

        world.arm._track_load = tracked  # type: ignore[method-assign]
        rig.attempt(book, offset_m=offset_mm / 1e3)
        return max(seen)

    assert contact_loads(0.0) < 0.02  # the fingers slid into the gaps
    pressed = contact_loads(12.0)  # the right plate lands on the top
    assert 0.02 < pressed < 0.5
