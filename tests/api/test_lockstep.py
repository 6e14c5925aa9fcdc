"""The executive's lockstep: under a simulated clock it waits for work due *between* ticks
(the tree's tick only polls), and the result arrives at the same tick on any machine."""

from __future__ import annotations

import threading

from bookbot_bt import api
from bookbot_bt.clock import SimClock
from bookbot_bt.registry import load_registry
from bookbot_bt.skills import SkillSpec
from bookbot_bt.skills.support.arm import WORK_WRITES
from bookbot_bt.skills.support.steps import Steps, StepSkill
from bookbot_bt.skills.support.work import offload

GATE = threading.Event()


def _slow() -> str:
    if not GATE.wait(10.0):
        raise AssertionError("the test never opened the gate")
    return "planned"


class SlowPlan(StepSkill):
    spec = SkillSpec(
        name="slow_plan_for_test",
        description="Offload a job charged 0.1 s that takes longer on the wall clock.",
        uses_drivers=False,
        writes={"/test/plan": "the job's result", **WORK_WRITES},
    )

    def steps(self) -> Steps:
        self.write("/test/plan", (yield from offload(self, "planning", 0.1, _slow)))


def test_the_world_waits_for_due_work_between_ticks_not_inside_them() -> None:
    registry = load_registry().with_skills(SlowPlan)
    tree = {"tree": "slow", "root": {"slow_plan_for_test": {}}}
    clock = SimClock()
    GATE.clear()
    timer = threading.Timer(0.2, GATE.set)
    with api.build(tree, registry=registry, clock=clock) as ex:
        statuses = [ex.tick()]
        timer.start()  # the job ends 0.2 s of wall time from now, well after its charge
        while statuses[-1] == api.Status.RUNNING and len(statuses) < 50:
            clock.advance(0.05)
            statuses.append(ex.tick())
        stats = ex.tick_stats()
        plan = ex.blackboard().get("/test/plan")
    # Due at 0.1 s: the result is taken on the tick at 0.1 s, as on a machine of any speed.
    assert statuses == [api.Status.RUNNING] * 2 + [api.Status.SUCCESS]
    assert plan == "planned"
    # The executive waited for it before that tick, outside the tree's tick.
    assert ex.lockstep_s > 0.0 and stats.max_ms < ex.lockstep_s * 1e3
