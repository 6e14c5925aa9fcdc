"""Putting a book back: the extraction's sequence in reverse, as named, timed phases.

```python
plan = plan_return(robot, q_now, slot, T_world_camera, shelf, margin_m=0.004)
# approach, lower, insert, release, swing_up, retreat
```
``slot`` is the book's pose-feature where it stood (as measured before it was taken, or a
stand-in with the gap's edges), from the frame taken at ``T_world_camera``; the robot
holds the book (``q_now``, typically the end of the extraction's ``carry``).

1. ``approach``: the book is brought in front of its slot, lifted by ``lift_m`` and
   ``pull_m`` out along the shelf's normal.
2. ``lower``: down by ``lift_m``. 3. ``insert``: pushed in along the normal to its place
   (all six joints, joint 6 included). 4. ``release``: the gripper opens to the
   thickness plus ``release_margin_m``. 5. ``swing_up``: joint 6 alone swings the fingers up out
   of the gaps, the gripper backs off ``standoff_m`` and the wrist turns back 90 degrees.
6. ``retreat``: the hand backs away ``retreat_m`` along the normal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from bookbot_bt.kinematics.book import BookFeature, at_height, book_box, book_target
from bookbot_bt.kinematics.collision import CollisionChecker
from bookbot_bt.kinematics.errors import PlanningError
from bookbot_bt.kinematics.extraction import (
    GRASP_HEIGHT_M,
    TARGET_BOOK,
    ExtractionPlan,
    check_phases,
)
from bookbot_bt.kinematics.grasp import arm_fixed, solve_grasp
from bookbot_bt.kinematics.motion import arm_phase, gripper_phase, line_path
from bookbot_bt.kinematics.robot import FloatArray, Robot
from bookbot_bt.kinematics.shelf import ShelfModel


def plan_return(
    robot: Robot,
    q_now: FloatArray,
    slot: BookFeature,
    T_world_camera: Any,
    shelf: ShelfModel,
    *,
    margin_m: float = 0.004,
    insert_m: float = 0.06,
    standoff_m: float = 0.05,
    swing_rad: float = np.pi / 2,
    pull_m: float = 0.25,
    lift_m: float = 0.03,
    retreat_m: float = 0.1,
    speed_scale: float = 0.8,
    target_name: str | None = None,
    grasp_height_m: float | None = GRASP_HEIGHT_M,
    release_margin_m: float | None = None,
    check_collisions: bool = True,
) -> ExtractionPlan:
    """Plan putting the held book back into ``slot`` (see the module docstring).

    Arguments are those of `plan_extraction`; ``retreat_m`` is the last move's length;
    ``grasp_height_m`` is where the fingers hold the book above the board: give the
    extraction plan's ``grasp_height_m`` (the default is the extraction's first choice,
    `GRASP_HEIGHT_M`; None: at the laser line). ``release_margin_m`` is the opening beyond
    the thickness to let go (default 1.5 ``margin_m``: a finger still brushing the book
    as it swings up would drag it out).

    Raises:
        PlanningError: a pose cannot be reached, or the book is too thick.
        CollisionError: a phase would hit the shelf or a book (names link and obstacle).
    """
    target = book_target(robot, slot, T_world_camera, shelf.T_world_shelf)
    if grasp_height_m is not None:
        target = at_height(target, grasp_height_m)
    release = 1.5 * margin_m if release_margin_m is None else release_margin_m
    opening = min(target.thickness_m + release, robot.max_gripper_opening_m)
    if opening > robot.max_gripper_opening_m:
        raise PlanningError(
            f"book {target.thickness_m * 1e3:.1f} mm thick plus {margin_m * 1e3:.1f} mm margin "
            f"exceeds the gripper's {robot.max_gripper_opening_m * 1e3:.0f} mm opening",
            phase="release",
        )
    held_width = robot.split(q_now).gripper_width_m
    geometry = solve_grasp(
        robot,
        q_now,
        target,
        shelf.T_world_shelf,
        width_m=held_width,
        insert_m=insert_m,
        standoff_m=standoff_m,
        swing_rad=swing_rad,
        phase="approach",
    )
    fixed = arm_fixed(robot)
    axis = np.asarray(geometry.pull_axis)
    T_in = geometry.T_world_grasp
    T_out = pin.SE3(T_in.rotation, T_in.translation - pull_m * axis)
    T_above = pin.SE3(T_out.rotation, T_out.translation + np.array([0.0, 0.0, lift_m]))
    # Solve the line backwards from the grasp, so the insertion is the same straight line.
    out_path = line_path(robot, geometry.q_grasp, "gripper", T_out, fixed=fixed, phase="insert")
    up_path = line_path(robot, out_path[-1], "gripper", T_above, fixed=fixed, phase="lower")
    q_above = up_path[-1]
    phases = [
        arm_phase(
            robot,
            "approach",
            "bring the book in front of its slot, lifted",
            [q_now, q_above],
            speed_scale=speed_scale,
        ),
        arm_phase(
            robot,
            "lower",
            "lower the book to the board's height",
            up_path[::-1],
            speed_scale=speed_scale,
        ),
        arm_phase(
            robot,
            "insert",
            "push the book in along the shelf's normal",
            out_path[::-1],
            speed_scale=speed_scale,
        ),
    ]
    released, q = gripper_phase(
        robot,
        "release",
        "open to let go of the book",
        geometry.q_grasp,
        opening,
        speed_scale=speed_scale,
    )
    phases.append(released)
    state = robot.split(q)
    with_width = [
        robot.configuration(robot.split(p).base, robot.split(p).arm, state.gripper_width_m)
        for p in (*geometry.move_in[::-1], *geometry.turn[::-1][1:])
    ]
    phases.append(
        arm_phase(
            robot,
            "swing_up",
            "swing the fingers up out of the gaps by j6, back off, turn the wrist back",
            [q, *with_width],
            speed_scale=speed_scale,
        )
    )
    q_back = phases[-1].q_end
    T_back = robot.fk(q_back, "gripper")
    retreat = line_path(
        robot,
        q_back,
        "gripper",
        pin.SE3(T_back.rotation, T_back.translation - retreat_m * axis),
        fixed=fixed,
        phase="retreat",
    )
    phases.append(
        arm_phase(robot, "retreat", "back away from the shelf", retreat, speed_scale=speed_scale)
    )
    if check_collisions:
        base_shelf = shelf.without(target_name) if target_name else shelf
        with_book = base_shelf.with_boxes([book_box(target, TARGET_BOOK)])
        held, placed = CollisionChecker(robot, base_shelf), CollisionChecker(robot, with_book)
        check_phases(
            phases,
            {
                "approach": held,
                "lower": held,
                "insert": held,
                "release": held,
                "swing_up": placed,
                "retreat": placed,
            },
        )
    return ExtractionPlan(
        tuple(phases), target, geometry.T_world_grasp, opening, target.height_above_board_m
    )
