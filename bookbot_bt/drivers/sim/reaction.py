"""What a book pressed by a finger presses back with, and what the servos feel of it.

The rules of `bookbot_bt.drivers.sim.contact` move a book out of a finger's way; moving
it takes a force, which the finger feels and the arm's servos must supply. Each rule's
force is the least that moves the book (the world is quasi-static):

- **aside** (the finger wedged into a gap): the board's friction under the books of the
  pushed chain, ``board_friction * m g`` summed, along the shelf;
- **tilt** (on the rounded top edge): the push at the top that tips a book about its far
  bottom edge, ``m g (t / 2) / h`` sideways;
- **back** (landed on the top): the finger drags the book back only through its pad's
  friction on the top, so it must press down by ``N`` with ``friction * N`` equal to the
  board's friction under the book, ``board_friction * (m g + N)``: ``N = board_friction
  m g / (friction - board_friction)``, several newtons for a 0.3 kg book. A finger that
  cannot press that hard (``push_force_n``), or whose pad slips on the cover before the
  book slides (``friction <= board_friction``), stalls on the top instead.

The force on the finger is the opposite of the one on the book, applied at the deepest
sample of the plate inside the book. `joint_torques` turns the forces on the plates into
the arm's joint torques by the Jacobian's transpose at those points (the servo's load is
that torque over its rated effort, with the readings' noise and lag: the arm driver).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray

#: Gravity, m/s^2.
GRAVITY = 9.81


@dataclass(frozen=True)
class Reaction:
    """A force the books press on a finger plate with.

    Attributes:
        plate: "finger_left" or "finger_right".
        point_world: where it acts (world frame, m).
        force_world: the force on the plate (world frame, N).
    """

    plate: str
    point_world: FloatArray
    force_world: FloatArray


def back_press_n(book: SimBook, friction: float, board_friction: float) -> float:
    """How hard a finger on a book's top must press for its pad to drag the book back
    over the board (N; infinite when the pad slips before the book slides)."""
    if friction <= board_friction + 1e-9:
        return float("inf")
    return board_friction * book.mass_kg * GRAVITY / (friction - board_friction)


def push_force_shelf(
    kind: str,
    amount: float,
    book: SimBook,
    *,
    board_friction: float,
    friction: float,
    chain_n: float = 0.0,
) -> FloatArray:
    """The force on the finger (shelf frame: x into the shelf, y along it, z up, N) while
    it moves ``book`` by rule ``kind`` ("aside", "tilt", "back") by ``amount`` (signed:
    m along y, rad of lean, m along x); ``chain_n`` is the friction of a pushed chain."""
    weight_n = book.mass_kg * GRAVITY
    if kind == "aside":
        # the book moves along sign(amount): the finger is pushed the other way
        return np.array([0.0, -np.sign(amount) * max(chain_n, board_friction * weight_n), 0.0])
    if kind == "tilt":
        side = book.thickness_m / 2 / max(book.height_m, 1e-3)
        return np.array([0.0, -np.sign(amount) * weight_n * side, 0.0])
    if kind == "back":
        press = back_press_n(book, friction, board_friction)
        drag = board_friction * (weight_n + press)
        return np.array([-drag, 0.0, press])
    return np.zeros(3)


def joint_torques(robot: Any, q: FloatArray, reactions: list[Reaction]) -> FloatArray:
    """The arm's joint torques (N m, the arm driver's joint order) that hold the plates
    against ``reactions`` at the model configuration ``q``: ``-J_p^T F`` per reaction,
    with ``J_p`` the linear Jacobian of the plate's point (the finger link's Jacobian
    moved to the point)."""
    arm = list(robot.arm_indices)
    out = np.zeros(len(arm))
    for reaction in reactions:
        link = f"{reaction.plate}_link"
        J = np.asarray(robot.jacobian(q, link))
        origin = np.asarray(robot.fk(q, link).translation)
        r = np.asarray(reaction.point_world) - origin
        # v_p = v_o + w x r = v_o - r x w
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        J_point = J[:3] - skew @ J[3:]
        out += -(J_point.T @ np.asarray(reaction.force_world))[arm]
    return out
