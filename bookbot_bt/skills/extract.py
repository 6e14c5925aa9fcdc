"""`extract`: pull the held book out along the shelf's normal and lift it clear."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, ArmSkill
from bookbot_bt.skills.support.causes import CAUSE_WRITES, fail
from bookbot_bt.skills.support.steps import SkillFailed, Steps


class Extract(ArmSkill):
    """Run the plan's "pull", "lift" and "carry" phases while watching the grip.

    The carry phase backs the held book off and up, clear of the shelf, before any other
    arm motion.

    If the gripper stops holding during the motion (the book slipped out of an
    off-centre grasp), the arm is stopped and the skill fails at once.
    """

    spec = SkillSpec(
        name="extract",
        description="Pull the held book out of the shelf and lift it, watching the grip.",
        params={
            "phases": Param(
                list,
                ["pull", "lift", "carry"],
                description="the plan's phases to run, in order",
            ),
        },
        reads={PLAN_KEY: "the extraction plan"},
        writes={
            EXECUTED_KEY: "the plan's phases run so far",
            "/fetch/extracted_s": "clock time the book was out",
            **CAUSE_WRITES,
        },
        uses_robot=True,
    )

    def steps(self) -> Steps:
        plan = self.plan()
        names = [str(name) for name in self.params["phases"]]
        missing = [name for name in names if plan.phase(name) is None]
        if missing:
            raise SkillFailed(f"the plan has no {', '.join(missing)} phase")
        gripper = self.drivers.gripper
        if not gripper.holding():
            raise SkillFailed("nothing in the gripper to pull out")

        def watch() -> None:
            if not gripper.holding():
                raise fail(self, "dropped", "the book slipped out of the gripper")

        yield from self.run_phases(plan, names, watch)
        watch()
        self.write("/fetch/extracted_s", self.clock.now())
        self.feedback_message = "book out"
