"""`navigate`: drive the base along the library's route graph to a shelf or a named pose."""

from __future__ import annotations

from bookbot_bt.skills.spec import Param, SkillSpec
from bookbot_bt.skills.support.context import library_map
from bookbot_bt.skills.support.steps import SkillFailed, Steps, StepSkill


class Navigate(StepSkill):
    """Drive to a shelf's stand pose (or a named pose) along the route graph.

    RUNNING while the base drives; SUCCESS on arrival; FAILURE with the base's reason
    when it reports one, or when the map knows no such shelf, pose or route.
    """

    spec = SkillSpec(
        name="navigate",
        description="Drive along the library's route graph to a shelf or a named pose.",
        params={
            "shelf": Param(str, "", description="shelf id to stand in front of ('' for pose)"),
            "pose": Param(str, "", description="a named pose of the map (home, desk, ...)"),
            "y_m": Param(
                float,
                0.0,
                unit="m",
                low=-2.0,
                high=2.0,
                description="stand in front of this shelf position (0 = middle, + = left)",
            ),
            "distance_m": Param(
                float,
                0.0,
                unit="m",
                low=0.0,
                high=2.0,
                description="base centre to the shelf's front edge (0 = the map's default)",
            ),
            "speed_mps": Param(
                float, 0.3, unit="m/s", low=0.01, high=0.3, description="driving speed"
            ),
            "tolerance_m": Param(
                float, 0.01, unit="m", low=0.001, high=0.2, description="arrival tolerance"
            ),
        },
        writes={
            "/nav/shelf": "the shelf the base stands at ('' after driving to a pose)",
            "/nav/goal": "the goal pose (bookbot_bt.drivers.interfaces.Pose2D, world frame)",
            "/nav/arrived_s": "clock time of arrival",
        },
    )

    def steps(self) -> Steps:
        shelf, pose = str(self.params["shelf"]), str(self.params["pose"])
        if bool(shelf) == bool(pose):
            raise SkillFailed("give exactly one of shelf and pose")
        library = library_map(self.config)
        if shelf:
            distance = float(self.params["distance_m"]) or None
            goal = library.stand_pose(shelf, y_m=float(self.params["y_m"]), distance_m=distance)
        else:
            goal = library.pose(pose)
        base = self.drivers.base
        waypoints = library.route(base.odometry(), goal)
        self.write("/nav/goal", goal)
        self.write("/nav/shelf", "")
        where = shelf or pose
        length_m = sum(
            a.distance_to(b) for a, b in zip([base.odometry(), *waypoints], waypoints, strict=False)
        )
        yield from self.await_goal(
            base,
            lambda: base.follow_path(
                waypoints,
                speed_mps=float(self.params["speed_mps"]),
                tolerance_m=float(self.params["tolerance_m"]),
            ),
            f"driving to {where} ({length_m:.1f} m)",
        )
        self.write("/nav/shelf", shelf)
        self.write("/nav/arrived_s", self.clock.now())
        self.feedback_message = f"at {where}"
