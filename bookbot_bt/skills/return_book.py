"""`return_book`: put the held book back into its gap on the shelf, inserted by joint 6."""

from __future__ import annotations

from functools import partial

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, WORK_WRITES, ArmSkill
from bookbot_bt.skills.support.books import ShelfBook, View, whole
from bookbot_bt.skills.support.context import shelf_place
from bookbot_bt.skills.support.gaps import gap_at, slot_pose
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.work import PLAN_CHARGE_S, offload


class ReturnBook(ArmSkill):
    """Insert the held book where it was taken from (``/target/book``'s shelf position).

    Needs a fresh scan of the board (``/shelf/books``) to find the gap the book left:
    FAILURE when a book now stands there or the gap is too narrow. The kinematics plan
    the reverse of the extraction ("approach", "lower", "insert", then "swing_up" by
    joint 6 and "retreat" after the fingers open); the target is cleared once the book is back.
    """

    spec = SkillSpec(
        name="return_book",
        description="Insert the held book back into the gap it came from (joint 6).",
        params={
            "margin_m": Param(
                float, 0.004, unit="m", low=0.0, high=0.02, description="finger clearance"
            ),
            "open_margin_m": Param(
                float, 0.006, unit="m", low=0.0, high=0.03, description="opening to let go"
            ),
        },
        reads={
            "/target/book": "where the book was taken from",
            "/shelf/books": "a fresh scan of the board",
            "/shelf/views": "the views of that scan",
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
        },
        writes={
            PLAN_KEY: "the return plan (bookbot_bt.skills.support.planner.ArmPlan)",
            EXECUTED_KEY: "the plan's phases run so far",
            "/target/book": "cleared (None) once the book is back",
            "/target/first": "cleared (None) once the book is back",
            **WORK_WRITES,
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        target = self.read("/target/book")
        if not isinstance(target, ShelfBook):
            raise SkillFailed("no record of where the book came from (/target/book)")
        gripper = self.drivers.gripper
        if not gripper.holding():
            raise SkillFailed("the gripper holds no book to return")
        views: tuple[View, ...] = tuple(self.read("/shelf/views", ()) or ())
        if not views:
            raise SkillFailed("no fresh scan of the board (scan_shelf first)")
        books = whole(self.read("/shelf/books", ()) or ())
        width_m = float(gripper.width())
        margin_m = float(self.params["margin_m"])
        gap = gap_at(books, target.y_center_m)
        if gap is None:
            raise SkillFailed("a book now stands where the book came from")
        if gap.width_m < width_m + 2.0 * margin_m:
            raise SkillFailed(
                f"the gap is {gap.width_m * 1e3:.0f} mm, the book {width_m * 1e3:.0f} mm"
            )
        half = width_m / 2.0 + margin_m
        y_m = min(max(target.y_center_m, gap.y_right_m + half), gap.y_left_m - half)
        view = min(views, key=lambda v: abs(v.y_m - y_m))
        slot = slot_pose(view, y_m, width_m, target.spine_x_m)
        shelf, board = self.read("/shelf/id"), self.read("/shelf/board")
        plan = yield from offload(
            self,
            "planning",
            PLAN_CHARGE_S,
            partial(
                self.planner().insertion,
                margin_m=margin_m,
                shelf=shelf_place(self.config, str(shelf), int(board)),
            ),
            slot,
            view.T_world_camera,
            self.base_pose(),
            self.q_arm(),
        )
        self.write(PLAN_KEY, plan)
        self.write(EXECUTED_KEY, [])
        yield from self.run_phases(plan, ["approach", "lower", "insert"])
        open_m = width_m + float(self.params["open_margin_m"])
        yield from self.await_goal(
            gripper, lambda: gripper.open_to(open_m), f"letting go at {open_m * 1e3:.0f} mm"
        )
        yield from self.run_phases(plan, ["swing_up", "retreat"])
        self.write("/target/book", None)
        self.write("/target/first", None)
        self.feedback_message = f"book back at shelf y {y_m * 1e3:+.0f} mm"
