"""`align_hand`: plan the extraction of the target and bring the hand in front of it."""

from __future__ import annotations

from functools import partial

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, WORK_WRITES, ArmSkill
from bookbot_bt.skills.support.books import ShelfBook
from bookbot_bt.skills.support.context import shelf_place
from bookbot_bt.skills.support.opening import WIDEN_KEY, opening_margin_m
from bookbot_bt.skills.support.planner import ShelfPlace
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.work import PLAN_CHARGE_S, offload


class AlignHand(ArmSkill):
    """Plan the paper's extraction for the target book and run its "approach" phase.

    The plan (section 3.2) comes from the kinematics: the hand in front of the book at the
    book's lean, then the later phases that `open_gripper`, `swing_down`, `grasp` and
    `extract` run.
    """

    spec = SkillSpec(
        name="align_hand",
        description="Plan the extraction of the target book; move the hand in front of it.",
        params={
            "margin_m": Param(
                float,
                0.010,
                unit="m",
                low=0.0,
                high=0.03,
                description="opening beyond the thickness (half each side), at most max_width_m",
            ),
            "max_width_m": Param(
                float, 0.07, unit="m", low=0.01, high=0.1, description="the widest opening"
            ),
        },
        reads={
            "/target/book": "the target's pose-feature",
            WIDEN_KEY: "extra opening a recovery asked for (m; absent = none)",
            "/shelf/id": "the shelf scanned",
            "/shelf/board": "the board scanned",
        },
        writes={
            PLAN_KEY: "the extraction plan (bookbot_bt.skills.support.planner.ArmPlan)",
            EXECUTED_KEY: "the plan's phases run so far",
            **WORK_WRITES,
        },
        uses_robot=True,
    )

    def shelf(self) -> ShelfPlace:
        shelf, board = self.read("/shelf/id"), self.read("/shelf/board")
        if shelf is None or board is None:
            raise SkillFailed("no scanned shelf on the blackboard (scan_shelf first)")
        return shelf_place(self.config, str(shelf), int(board))

    def steps(self) -> Steps:
        book = self.read("/target/book")
        if not isinstance(book, ShelfBook):
            raise SkillFailed("no target book on the blackboard (locate_spine first)")
        margin_m = opening_margin_m(
            book.thickness_m,
            float(self.params["margin_m"]) + float(self.read(WIDEN_KEY, 0.0) or 0.0),
            float(self.params["max_width_m"]),
        )
        plan = yield from offload(
            self,
            "planning",
            PLAN_CHARGE_S,
            partial(
                self.planner().extraction,
                margin_m=margin_m,
                shelf=self.shelf(),
            ),
            book.pose,
            book.view.T_world_camera,
            self.base_pose(),
            self.q_arm(),
        )
        self.write(PLAN_KEY, plan)
        self.write(EXECUTED_KEY, [])
        yield from self.run_phases(plan, ["approach"])
        self.feedback_message = f"hand in front of the book ({book.describe()})"
