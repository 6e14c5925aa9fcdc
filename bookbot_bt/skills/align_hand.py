"""`align_hand`: plan the extraction of the target and bring the hand in front of it."""

from __future__ import annotations

from functools import partial

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.arm import EXECUTED_KEY, PLAN_KEY, WORK_WRITES, ArmSkill
from bookbot_bt.skills.support.books import ShelfBook, shifted
from bookbot_bt.skills.support.context import shelf_place
from bookbot_bt.skills.support.gaps import side_gaps
from bookbot_bt.skills.support.opening import (
    SPARE_M,
    WIDEN_KEY,
    Entry,
    entry_between,
    opening_margin_m,
)
from bookbot_bt.skills.support.planner import ShelfPlace
from bookbot_bt.skills.support.row import AROUND_KEY
from bookbot_bt.skills.support.steps import SkillFailed, Steps
from bookbot_bt.skills.support.work import PLAN_CHARGE_S, offload


class AlignHand(ArmSkill):
    """Plan the paper's extraction for the target book and run its "approach" phase.

    The plan (section 3.2) comes from the kinematics: the hand in front of the book at the
    book's lean, then the later phases that `open_gripper`, `swing_down`, `grasp` and
    `extract` run.

    With ``gap_entry`` the fingers enter where the close look measured the gaps beside the
    book (`/target/around`): each finger's clearance is chosen from its gap
    (`bookbot_bt.skills.support.opening.clearance_m`: at least half of ``margin_m``, more
    where the gap is wide, up to ``most_clearance_m``), the opening is the thickness plus
    both (within ``max_width_m``), and the gripper's centre moves toward the wider gap.
    Without a neighbour seen on a side, that side keeps half the margin.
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
            "gap_entry": Param(
                bool,
                False,
                description="choose each finger's clearance from the gap the close look"
                " measured beside the book (false: half the margin each side)",
            ),
            "edge_m": Param(
                float,
                0.002,
                unit="m",
                low=0.0,
                high=0.01,
                description="how far a finger may land on a book's rounded top edge and still"
                " slide off into the gap",
            ),
            "tip_m": Param(
                float,
                0.006,
                unit="m",
                low=0.0,
                high=0.02,
                description="beyond this a finger landing on a book is on its top (presses it)",
            ),
            "most_clearance_m": Param(
                float,
                0.015,
                unit="m",
                low=0.0,
                high=0.035,
                description="the most clearance a wide gap gives a finger (at least half the"
                " margin)",
            ),
            "finger_m": Param(
                float,
                0.0015,
                unit="m",
                low=0.0,
                high=0.01,
                description="finger plate thickness when the planner's robot model does not"
                " give it",
            ),
        },
        reads={
            "/target/book": "the target's pose-feature",
            AROUND_KEY: "the books the close look saw whole (the gaps beside the target)",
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
        margin = float(self.params["margin_m"]) + float(self.read(WIDEN_KEY, 0.0) or 0.0)
        entry = self.entry(book, margin) if bool(self.params["gap_entry"]) else None
        if entry is not None:
            margin = entry.margin_m
            book = shifted(book, entry.shift_m)
        # the planner opens to the thickness of the camera-frame observation, which may be
        # a millimetre more than the shelf frame's: the gripper's limit holds for both
        thickness_m = max(book.thickness_m, float(book.pose.thickness))
        margin_m = opening_margin_m(thickness_m, margin, float(self.params["max_width_m"]))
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
        where = f"; {entry.describe()}" if entry is not None else ""
        self.feedback_message = f"hand in front of the book ({book.describe()}{where})"

    def entry(self, book: ShelfBook, margin_m: float) -> Entry | None:
        """The fingers' clearances from the gaps the close look saw beside ``book`` (None
        when it saw no books there)."""
        around = [b for b in (self.read(AROUND_KEY, ()) or ()) if isinstance(b, ShelfBook)]
        seen = [b for b in around if b.overlap_m(book) > 0.0]
        if not seen:
            return None
        target = max(seen, key=lambda b: b.overlap_m(book))
        left, right = side_gaps(target, around)
        return entry_between(
            left,
            right,
            finger_m=self.finger_m(),
            edge_m=float(self.params["edge_m"]),
            tip_m=float(self.params["tip_m"]),
            least_m=0.5 * margin_m,
            most_m=max(0.5 * margin_m, float(self.params["most_clearance_m"])),
            room_m=float(self.params["max_width_m"])
            - SPARE_M
            - max(book.thickness_m, float(book.pose.thickness)),
        )

    def finger_m(self) -> float:
        """The finger plates' thickness: the robot model's, else the ``finger_m`` param."""
        geometry = getattr(getattr(self.planner(), "robot", None), "finger_geometry", None)
        thickness = getattr(geometry, "thickness_m", None)
        return float(thickness) if thickness is not None else float(self.params["finger_m"])
