"""`swing_down`: turn the wrist and swing the gripper down over the book by joint 6."""

from __future__ import annotations

import numpy as np

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, START_TOLERANCE_RAD, ArmSkill
from bookbot_bt.skills.support.causes import CAUSE_WRITES, fail
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.touch import TouchWatch
from bookbot_bt.skills.support.trajectories import start_from

#: Joints slower than this are still (rad/s).
STILL_RPS = 0.02

#: Load readings (one a tick) taken at rest before the swing: each joint's free load.
FREE_READINGS = 6

#: Ticks in a row a still, loaded joint must press before the swing is stopped.
PRESSING_TICKS = 2


class SwingDown(ArmSkill):
    """Run the plan's "swing_down" phase: wrist turned 90 degrees, gripper swung down by
    joint 6 alone on an inclined path into the gaps on both sides of the book (the
    paper's figure 13b), checking on every tick that no finger has landed on a spine.

    A finger landing on a book shows in the joints: a joint the plan holds still feels
    the finger pressing (its load departs from its free load by ``touch_load``:
    `bookbot_bt.skills.support.touch`), the arm holds still against a load above
    ``max_load`` while the plan moves on (two ticks in a row), a joint falls behind the
    planned motion by more than ``max_error_rad``, or the arm reports an overload.
    The arm is then stopped at once, before the finger presses the book farther, and the
    skill fails with cause "stall"; the recovery lifts the fingers out.
    """

    spec = SkillSpec(
        name="swing_down",
        description="Swing the open gripper down over the book by joint 6 (inclined entry).",
        params={
            "max_error_rad": Param(
                float,
                0.4,
                unit="rad",
                low=0.005,
                high=1.0,
                description="a joint this far behind the plan is blocked (beyond the lag of its"
                " acceleration limit)",
            ),
            "touch_load": Param(
                float,
                0.07,
                low=0.0,
                high=1.0,
                description="a joint the plan holds still whose load departs this far from"
                " its free load is holding a finger pressing on a book (0 = not watched)",
            ),
            "touch_ticks": Param(
                int,
                10,
                low=2,
                high=40,
                description="readings (one a tick) whose mean must depart by touch_load: a"
                " press that lasts (a finger riding a spine's top, pushing the book back),"
                " not one that glances off into the gap",
            ),
            "touch_least": Param(
                int,
                4,
                low=1,
                high=40,
                description="... or fewer, down to this many, against touch_load scaled by"
                " sqrt(touch_ticks / readings): a strong press felt sooner, before it drags"
                " the book far back",
            ),
            "max_load": Param(
                float,
                0.6,
                low=0.05,
                high=1.0,
                description="a still joint loaded beyond this (of its rated torque) is pressing",
            ),
        },
        reads={PLAN_KEY: "the extraction plan"},
        writes={EXECUTED_KEY: "the plan's phases run so far", **CAUSE_WRITES},
        uses_robot=True,
    )

    def steps(self) -> Steps:
        plan = self.plan()
        trajectory = plan.phase("swing_down")
        if trajectory is None:
            raise SkillFailed("the plan has no swing_down phase")
        arm = self.drivers.arm
        touch_load = float(self.params["touch_load"])
        free = []
        if touch_load > 0.0:
            # the free loads: the arm at rest in front of the book, before the swing
            for _ in range(FREE_READINGS):
                free.append(np.nan_to_num(np.asarray(arm.joint_loads(), dtype=float)))
                yield
        try:
            joined = start_from(trajectory, self.q_arm(), START_TOLERANCE_RAD)
        except ValueError as error:
            raise SkillFailed(f"swing down: {error}") from None
        touch = (
            TouchWatch(
                joined,
                np.mean(free, axis=0),
                threshold=touch_load,
                window=int(self.params["touch_ticks"]),
                least=int(self.params["touch_least"]),
            )
            if free
            else None
        )
        self.write(EXECUTED_KEY, [*self.executed(), "swing_down"])
        started_s = self.clock.now()
        limit = float(self.params["max_error_rad"])
        names = tuple(arm.joint_names)

        max_load = float(self.params["max_load"])
        pressing = [0]

        def watch() -> None:
            t_s = min(self.clock.now() - started_s, joined.duration_s)
            error = np.abs(self.q_arm() - joined.sample(t_s))
            worst = int(np.argmax(error))
            if float(error[worst]) > limit:
                raise fail(
                    self,
                    "stall",
                    f"swing down: {names[worst]} is {float(error[worst]):.3f} rad behind the"
                    " plan: a finger landed on a book",
                )
            readings = np.asarray(arm.joint_loads(), dtype=float)
            velocities = np.asarray(arm.joint_velocities(), dtype=float)
            felt = touch.update(t_s, readings, velocities) if touch is not None else None
            if felt is not None:
                joint, departure = felt
                raise fail(
                    self,
                    "stall",
                    f"swing down: {names[joint]}, held still, feels a load {departure:+.2f} off"
                    " its free load: a finger is pressing on a book",
                )
            # A joint held still against a load while the plan moves on: pressing.
            loads = np.abs(np.nan_to_num(readings))
            still = float(np.max(np.abs(velocities))) < STILL_RPS
            moving = t_s < joined.duration_s - 1e-9
            pressing[0] = pressing[0] + 1 if moving and still and loads.max() > max_load else 0
            if pressing[0] >= PRESSING_TICKS:
                joint = names[int(np.argmax(loads))]
                raise fail(
                    self,
                    "stall",
                    f"swing down: {joint} holds still at load {loads.max():.2f} while the plan"
                    " moves on: a finger is pressing on a book",
                )

        try:
            yield from self.await_goal(arm, lambda: arm.follow(joined), "swing down", watch)
        except SkillFailed as error:
            if "stall" in str(error) or "landed" in str(error):
                raise fail(self, "stall", str(error)) from None
            raise
        self.feedback_message = "fingers beside the book"
