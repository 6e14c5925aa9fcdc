"""`open_gripper`: open the fingers to the target book's thickness plus a margin."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.books import ShelfBook
from bookbot_bt.skills.support.opening import WIDEN_KEY, opening_margin_m
from bookbot_bt.skills.support.planner import ArmPlan
from bookbot_bt.skills.support.steps import SkillFailed, Steps, StepSkill


class OpenGripper(StepSkill):
    """Open to the plan's opening (``thickness + margin_m`` without a plan, within
    ``max_width_m``); FAILURE if the fingers stop short (blocked)."""

    spec = SkillSpec(
        name="open_gripper",
        description="Open the fingers to the target book's thickness plus a margin.",
        params={
            "margin_m": Param(
                float,
                0.010,
                unit="m",
                low=0.0,
                high=0.03,
                description="clearance added to the thickness (without a plan's opening)",
            ),
            "max_width_m": Param(
                float, 0.07, unit="m", low=0.01, high=0.1, description="the widest opening"
            ),
            "tolerance_m": Param(
                float,
                0.002,
                unit="m",
                low=0.0,
                high=0.01,
                description="how far short of the goal the fingers may stop",
            ),
        },
        reads={
            "/target/book": "the target book's pose-feature",
            "/plan/extraction": "the extraction plan (its opening is used when there is one)",
            WIDEN_KEY: "extra opening a recovery asked for (m; absent = none)",
        },
        writes={"/plan/gripper_width_m": "the commanded opening"},
    )

    def steps(self) -> Steps:
        book = self.read("/target/book")
        if not isinstance(book, ShelfBook):
            raise SkillFailed("no target book on the blackboard (locate_spine first)")
        plan = self.read("/plan/extraction")
        if isinstance(plan, ArmPlan) and plan.gripper_width_m > book.thickness_m:
            width_m = float(plan.gripper_width_m)
        else:
            margin_m = float(self.params["margin_m"]) + float(self.read(WIDEN_KEY, 0.0) or 0.0)
            max_m = float(self.params["max_width_m"])
            width_m = book.thickness_m + opening_margin_m(book.thickness_m, margin_m, max_m)
        if width_m > float(self.params["max_width_m"]) or width_m <= book.thickness_m:
            # a book as thick as the gripper opens
            raise SkillFailed(
                f"{book.thickness_m * 1e3:.1f} mm + margin is wider than the gripper opens"
            )
        gripper = self.drivers.gripper
        self.write("/plan/gripper_width_m", width_m)
        yield from self.await_goal(
            gripper, lambda: gripper.open_to(width_m), f"opening to {width_m * 1e3:.1f} mm"
        )
        reached_m = float(gripper.width())
        if abs(reached_m - width_m) > float(self.params["tolerance_m"]):
            raise SkillFailed(
                f"the fingers stopped at {reached_m * 1e3:.1f} mm, not {width_m * 1e3:.1f} mm"
            )
        self.feedback_message = f"open to {reached_m * 1e3:.1f} mm"
