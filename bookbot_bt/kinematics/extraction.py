"""Taking a book off the shelf: the paper's sequence (3.2) as named, timed phases.

```python
plan = plan_extraction(robot, q_now, book, T_world_camera, shelf, margin_m=0.004)
for phase in plan.phases:            # approach, open, swing_down, grasp, pull, lift, carry
    phase.trajectory                 # ArmTrajectory of j1..j6, or None
    phase.gripper_width_m            # opening to command, or None
```
1. ``approach``: the hand moves in front of the book, at the book's lean, gripper stowed.
2. ``open``: the gripper opens to the book's thickness plus ``margin_m``.
3. ``swing_down``: the wrist (j5) turns 90 degrees, the gripper moves in with its
   fingers up, and joint 6 alone swings them down into the gaps on both sides.
4. ``grasp``: the fingers close to the thickness less ``squeeze_m``.
5. ``pull``: the gripper draws the book out along the shelf's normal (``pull_m``).
6. ``lift``: up by ``lift_m``. 7. ``carry``: back by ``carry_back_m`` and up by ``carry_up_m``.

The base stays where it is (IK with the base joints held). Every phase is checked for
collisions against ``shelf`` (plus the target book until it is held); a hit raises
`CollisionError` naming the link and the obstacle.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from bookbot_bt.kinematics.book import BookFeature, BookTarget, at_height, book_box, book_target
from bookbot_bt.kinematics.collision import CollisionChecker
from bookbot_bt.kinematics.errors import CollisionError, PlanningError
from bookbot_bt.kinematics.grasp import approach_path, arm_fixed, solve_grasp
from bookbot_bt.kinematics.motion import Phase, arm_phase, gripper_phase, line_path
from bookbot_bt.kinematics.robot import FloatArray, Robot
from bookbot_bt.kinematics.shelf import ShelfModel

#: The name of the target book's box in collision messages.
TARGET_BOOK = "target_book"
#: Where the fingers hold a book by default, above the board (m): low, where the gaps
#: between leaning books are widest; plan_return assumes it unless told.
GRASP_HEIGHT_M = 0.06
#: The phases in which the fingers enter the gaps (a hit there may be avoided lower down).
ENTRY_PHASES = ("approach", "open", "swing_down")


@dataclass(frozen=True)
class ExtractionPlan:
    """A planned sequence of phases.

    Attributes:
        phases: in execution order.
        book: the located target book.
        T_world_grasp: the gripper frame's pose when it holds the book (pin.SE3).
        opening_m: the gripper opening used to enter the gaps.
        grasp_height_m: how high above the board the fingers hold the book (pass it to
            `plan_return` to put the book back as it is held).
    """

    phases: tuple[Phase, ...]
    book: BookTarget
    T_world_grasp: Any
    opening_m: float
    grasp_height_m: float = float("nan")

    def phase(self, name: str) -> Phase:
        """The phase called ``name``."""
        for phase in self.phases:
            if phase.name == name:
                return phase
        raise KeyError(f"no phase {name!r}; phases: {', '.join(self.names)}")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(phase.name for phase in self.phases)

    @property
    def duration_s(self) -> float:
        return float(sum(phase.duration_s for phase in self.phases))

    @property
    def q_end(self) -> FloatArray:
        return self.phases[-1].q_end


def check_phases(phases: Sequence[Phase], checkers: dict[str, CollisionChecker]) -> None:
    """Check each phase's waypoints with its checker (by phase name)."""
    for phase in phases:
        checker = checkers.get(phase.name)
        if checker is None:
            continue
        times = None
        if phase.trajectory is not None and len(phase.waypoints) == phase.trajectory.times_s.size:
            times = phase.trajectory.times_s
        checker.check_path(phase.waypoints, phase=phase.name, times_s=times)


def plan_extraction(
    robot: Robot,
    q_now: FloatArray,
    book: BookFeature,
    T_world_camera: Any,
    shelf: ShelfModel,
    *,
    margin_m: float = 0.004,
    insert_m: float = 0.06,
    standoff_m: float = 0.05,
    approach_clearance_m: float = 0.08,
    swing_rad: float = np.pi / 2,
    squeeze_m: float = 0.002,
    pull_m: float = 0.25,
    lift_m: float = 0.03,
    carry_back_m: float = 0.05,
    carry_up_m: float = 0.05,
    speed_scale: float = 0.8,
    target_name: str | None = None,
    grasp_heights_m: Sequence[float | None] = (GRASP_HEIGHT_M, None),
    check_collisions: bool = True,
) -> ExtractionPlan:
    """Plan taking ``book`` (a SENSOR.md pose-feature in the camera frame) off the shelf.

    Args:
        robot: the model.
        q_now: the present configuration (the scan pose, typically).
        book: the target's pose-feature, from the frame taken at ``T_world_camera``.
        T_world_camera: the camera's pose (pin.SE3) when that frame was taken.
        shelf: the board, back and neighbouring books (`ShelfModel`); the target book's
            own box is added by the planner (``target_name`` drops a box of the caller's
            that stands for the target).
        margin_m: opening beyond the thickness (half on each side of the book).
        insert_m: how far past the spine the fingertips reach.
        standoff_m: gripper distance out from its grasp place before it moves in.
        approach_clearance_m: the approach ends with a straight line this long along the
            shelf's normal.
        swing_rad: joint 6's swing from fingers-up to fingers-in.
        squeeze_m: closing below the thickness when grasping.
        pull_m, lift_m, carry_back_m, carry_up_m: lengths of the last three moves.
        speed_scale: fraction of the velocity limits the arm may use.
        grasp_heights_m: where to hold the book, above the board, tried in turn while the
            entry (approach, open, swing_down) would hit something; None is the laser
            line's height. Low first: books leaning on each other leave the widest gaps
            near the board.
        check_collisions: False skips the collision checks (for tests of geometry).

    Raises:
        PlanningError: a pose cannot be reached, or the book is too thick.
        CollisionError: a phase would hit the shelf or a book (names link and obstacle).
    """
    located = book_target(robot, book, T_world_camera, shelf.T_world_shelf)
    opening = located.thickness_m + margin_m
    if opening > robot.max_gripper_opening_m:
        raise PlanningError(
            f"book {located.thickness_m * 1e3:.1f} mm thick plus {margin_m * 1e3:.1f} mm margin "
            f"exceeds the gripper's {robot.max_gripper_opening_m * 1e3:.0f} mm opening",
            phase="open",
        )

    def _plan(target: BookTarget) -> ExtractionPlan:
        geometry = solve_grasp(
            robot,
            q_now,
            target,
            shelf.T_world_shelf,
            width_m=opening,
            insert_m=insert_m,
            standoff_m=standoff_m,
            swing_rad=swing_rad,
            phase="approach",
        )
        fixed = arm_fixed(robot)
        width_now = robot.split(q_now).gripper_width_m
        state = robot.split(geometry.q_approach)
        q_approach = robot.configuration(state.base, state.arm, width_now)
        phases = [
            arm_phase(
                robot,
                "approach",
                "hand in front of the book at its lean, gripper stowed",
                approach_path(
                    robot,
                    q_now,
                    q_approach,
                    geometry.pull_axis,
                    clearance_m=approach_clearance_m,
                    phase="approach",
                ),
                speed_scale=speed_scale,
            )
        ]
        opened, q = gripper_phase(
            robot,
            "open",
            "open to the thickness plus the margin",
            q_approach,
            opening,
            speed_scale=speed_scale,
        )
        phases.append(opened)
        phases.append(
            arm_phase(
                robot,
                "swing_down",
                "turn the wrist 90 deg, move in fingers up, swing down into the gaps by j6",
                [q, *geometry.turn[1:], *geometry.move_in[1:], geometry.q_grasp],
                speed_scale=speed_scale,
            )
        )
        grasped, q = gripper_phase(
            robot,
            "grasp",
            "close on the book",
            geometry.q_grasp,
            max(target.thickness_m - squeeze_m, 0.0),
            speed_scale=speed_scale,
        )
        phases.append(grasped)
        axis = np.asarray(geometry.pull_axis)
        T = robot.fk(q, "gripper")
        pull_end = _shifted(T, -pull_m * axis)
        pull = line_path(robot, q, "gripper", pull_end, fixed=fixed, phase="pull")
        phases.append(
            arm_phase(
                robot,
                "pull",
                "draw the book out along the shelf's normal",
                pull,
                speed_scale=speed_scale,
            )
        )
        lift_end = _shifted(pull_end, np.array([0.0, 0.0, lift_m]))
        lift = line_path(robot, pull[-1], "gripper", lift_end, fixed=fixed, phase="lift")
        phases.append(
            arm_phase(
                robot, "lift", "lift the book clear of the board", lift, speed_scale=speed_scale
            )
        )
        carry_end = _shifted(lift_end, -carry_back_m * axis + np.array([0.0, 0.0, carry_up_m]))
        carry = line_path(robot, lift[-1], "gripper", carry_end, fixed=fixed, phase="carry")
        phases.append(
            arm_phase(
                robot,
                "carry",
                "bring the book back toward the robot",
                carry,
                speed_scale=speed_scale,
            )
        )
        if check_collisions:
            base_shelf = shelf.without(target_name) if target_name else shelf
            with_book = base_shelf.with_boxes([book_box(target, TARGET_BOOK)])
            before, held = CollisionChecker(robot, with_book), CollisionChecker(robot, base_shelf)
            check_phases(
                phases,
                {
                    "approach": before,
                    "open": before,
                    "swing_down": before,
                    "grasp": held,
                    "pull": held,
                    "lift": held,
                    "carry": held,
                },
            )
        return ExtractionPlan(
            tuple(phases), target, geometry.T_world_grasp, opening, target.height_above_board_m
        )

    first: CollisionError | None = None
    for height in grasp_heights_m:
        target = located if height is None else at_height(located, height)
        try:
            return _plan(target)
        except CollisionError as error:
            # A neighbour leaning over the gap may leave room lower down: try there.
            if error.phase not in ENTRY_PHASES:
                raise
            first = first or error
    assert first is not None
    raise first


def _shifted(T: Any, offset_world: np.ndarray) -> Any:
    import pinocchio as pin

    return pin.SE3(T.rotation, T.translation + offset_world)
