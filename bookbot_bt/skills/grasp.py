"""`grasp`: close the fingers on the book and check they hold about its thickness."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.books import ShelfBook
from bookbot_bt.skills.support.causes import CAUSE_WRITES, REJECTED_KEY, fail
from bookbot_bt.skills.support.held import EXPECTED_KEY, check_held
from bookbot_bt.skills.support.steps import SkillFailed, Steps


class Grasp(ArmSkill):
    """A gentle close that stops on contact, then the plan's "grasp" phase if it has one.

    FAILURE when the fingers close on nothing, or hold an object whose width is not the
    book's thickness (two books, a corner, a neighbour).
    """

    spec = SkillSpec(
        name="grasp",
        description="Close the fingers gently on the book; check the width held.",
        params={
            "force_n": Param(float, 10.0, unit="N", low=1.0, high=40.0, description="grip force"),
            "tolerance_m": Param(
                float,
                0.004,
                unit="m",
                low=0.0,
                high=0.02,
                description="held width may differ from the thickness by this much",
            ),
            "catalogue_tolerance_m": Param(
                float,
                0.003,
                unit="m",
                low=0.0,
                high=0.02,
                description="held width against the catalogue's thickness, when it gives one",
            ),
        },
        reads={
            "/target/book": "the target's pose-feature",
            EXPECTED_KEY: "the catalogue's thickness (m; 0 = none)",
            PLAN_KEY: "the extraction plan",
        },
        writes={
            "/hand/grasp_width_m": "the width the fingers stopped at",
            **CAUSE_WRITES,
            REJECTED_KEY: "the books that proved not to be the target",
            EXECUTED_KEY: "the plan's phases run so far",
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        book = self.read("/target/book")
        if not isinstance(book, ShelfBook):
            raise SkillFailed("no target book on the blackboard (locate_spine first)")
        gripper = self.drivers.gripper
        force = float(self.params["force_n"])
        yield from self.await_goal(gripper, lambda: gripper.grasp(force_n=force), "closing")
        width_m = float(gripper.width())
        self.write("/hand/grasp_width_m", width_m)
        if not gripper.holding():
            message = f"the fingers closed on nothing (width {width_m * 1e3:.1f} mm)"
            raise fail(self, "empty", message)
        wrong = check_held(self, book, width_m)
        if wrong:
            raise fail(self, "wrong_width", wrong)
        if self.read(PLAN_KEY) is not None:
            yield from self.run_phases(self.plan(), ["grasp"])
        self.feedback_message = f"holding {width_m * 1e3:.1f} mm"
