"""The bench's injected faults in the physics world (``sim.fault: {kind, book}``).

The same three faults as the geometric world (`bookbot_bt.drivers.sim.faults`), each
firing at most once, made with MuJoCo's means instead of rules:

- **stack**: once the fingers hold the named book, the neighbour across the narrower
  seam that touches it and stands beside it (`faults.stacked`) is welded to it (an
  equality constraint between the two bodies, built inactive and switched on at their
  relative pose then): it comes out stuck to its cover, its weight on the same pads.
- **neighbour**: when the gripper is told to close while the named book is between the
  fingers, it and the neighbour that fits the opening swap places in the row (the span
  they fill stays), as if the hand had come down one book aside: the fingers close on
  the neighbour.
- **drop**: once the held book is 5 cm clear of the board's front edge, the finger
  servos go limp for `LIMP_S` (their force limit 0): it falls out of the open hand, and
  the fingers then close on nothing.

Nothing a skill can read says that a fault fired; the world logs and marks it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from bookbot_bt.drivers.sim import faults
from bookbot_bt.drivers.sim.books import SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray
from bookbot_bt.drivers.sim.physics import scene
from bookbot_bt.drivers.sim.physics.materials import CONTACT_TIMECONST_S

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.physics.world import PhysicsWorld

#: How long the finger servos stay limp when an injected drop fires, s.
LIMP_S = 0.4
#: The named book is between the fingers when their middle is this close to its middle
#: along the row, beyond half its thickness, m.
BETWEEN_M = 0.004


def weld_name(target: str, other: str) -> str:
    return f"fault:{target}+{other}"


def add_welds(spec: Any, fault: tuple[str, str] | None, rows: list[list[SimBook]]) -> None:
    """For a stack fault, one inactive weld from the named book to each neighbour."""
    if fault is None or fault[0] != "stack":
        return
    for row in rows:
        ordered = sorted(row, key=lambda b: -float(b.T_shelf_book[1, 3]))
        ids = [b.id for b in ordered]
        if fault[1] not in ids:
            continue
        k = ids.index(fault[1])
        for j in (k - 1, k + 1):
            if 0 <= j < len(ids):
                weld = spec.add_equality()
                weld.name = weld_name(fault[1], ids[j])
                weld.type = mujoco.mjtEq.mjEQ_WELD
                weld.objtype = mujoco.mjtObj.mjOBJ_BODY
                weld.name1 = scene.book_body_name(fault[1])
                weld.name2 = scene.book_body_name(ids[j])
                weld.active = False
                weld.solref = [CONTACT_TIMECONST_S, 1.0]  # as stiff as the contacts


class PhysicsFaults:
    """The injected fault of one physics world, fired from its steps and its gripper."""

    def __init__(self, world: PhysicsWorld) -> None:
        self.world = world
        self.limp_until_s = -1.0

    def _armed(self, kind: str) -> SimBook | None:
        world = self.world
        if world.fault is None or world.fault_fired or world.fault[0] != kind:
            return None
        return world.books.get(world.fault[1])

    def on_close(self) -> None:
        """The gripper is told to close: a neighbour fault swaps the books now."""
        target = self._armed("neighbour")
        if target is None or not self._between(target):
            return
        opening = self.world.opening_m()
        fitting = [n for _, n in faults.neighbours(self.world, target) if n.thickness_m < opening]
        if fitting:
            other = fitting[0]
            faults.swap(self.world, target, other)
            faults.fire(
                self.world, f"neighbour: the fingers hold {other.id} instead of {target.id}"
            )

    def after_step(self) -> None:
        """A stack fault welds on once the book is held; a drop fault lets go off the board."""
        if self.world.fault is None or self.world.fault_fired:
            return
        stack = self._armed("stack")
        if stack is not None and self._held(stack):
            self._weld(stack)
        drop = self._armed("drop")
        if drop is not None and self._held(drop):
            front = drop.T_shelf_book @ np.array([drop.depth_m, 0.0, 0.0, 1.0])
            if float(front[0]) < -faults.DROP_CLEAR_M:
                self.limp_until_s = self.world.now_s + LIMP_S
                faults.fire(self.world, f"drop: {drop.id} slips out on its way from the shelf")

    def finger_force_n(self, force_n: float) -> float:
        """The finger servos' force limit now (0 while limp)."""
        return 0.0 if self.world.now_s < self.limp_until_s else force_n

    def _held(self, book: SimBook) -> bool:
        world = self.world
        body = world.model.body(scene.book_body_name(book.id)).id
        return body in world.held_ids() and world.gripper.holding()

    def _between(self, book: SimBook) -> bool:
        world = self.world
        where = world.workplace(world.tips(world.hand()))
        if where is None or where[0].id != book.shelf or where[1] != book.board:
            return False
        shelf = where[0]
        tips = world.tips(world.hand())
        _, sy = shelf.to_shelf(float(tips[0]), float(tips[1]))
        return abs(sy - float(book.T_shelf_book[1, 3])) < book.thickness_m / 2 + BETWEEN_M

    def _weld(self, target: SimBook) -> None:
        world = self.world
        stuck = faults.stacked(target, faults.neighbours(world, target), world.initial)
        for other in [stuck] if stuck is not None else []:
            name = weld_name(target.id, other.id)
            try:
                eq = world.model.equality(name).id
            except KeyError:
                continue
            _set_relpose(world.model, world.data, eq, target.id, other.id)
            world.data.eq_active[eq] = 1
            faults.fire(world, f"stack: {other.id} comes out stuck to {target.id}")
            return


def _set_relpose(model: Any, data: Any, eq: int, body1: str, body2: str) -> None:
    """Weld ``body2`` to ``body1`` where it is now (MuJoCo's eq_data: anchor, then the
    pose of body2 in body1's frame: position, quaternion)."""
    a = model.body(scene.book_body_name(body1)).id
    b = model.body(scene.book_body_name(body2)).id
    Ra: FloatArray = data.xmat[a].reshape(3, 3)
    rel = Ra.T @ (data.xpos[b] - data.xpos[a])
    qa_inv = np.zeros(4)
    mujoco.mju_negQuat(qa_inv, data.xquat[a])
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, qa_inv, data.xquat[b])
    model.eq_data[eq, 0:3] = 0.0
    model.eq_data[eq, 3:6] = rel
    model.eq_data[eq, 6:10] = q
    model.eq_data[eq, 10] = 1.0
