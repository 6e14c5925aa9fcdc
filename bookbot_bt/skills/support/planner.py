"""What the arm skills need from the kinematics library, as one protocol.

`Planner` is the seam between the skills and `bookbot_bt.kinematics`: a scan pose for a
place on a shelf, the camera's pose for the arm's joints, the paper's extraction motion
(section 3.2) for a book, the reverse motion for putting one back, and the rest poses.
Every trajectory it hands out is in the arm driver's joint order, ready for
``Arm.follow``. `planner_for(robot)` turns the run's kinematic model into a `Planner`
(skill tests hand in a scripted one instead).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from bookbot_bt.drivers.interfaces import FloatArray, JointTrajectory, Pose2D

if TYPE_CHECKING:
    from bookbot_bt.perception.pose import BookPose

#: The phases of an extraction, in the order they run (the paper's section 3.2).
EXTRACTION_PHASES = ("approach", "open", "swing_down", "grasp", "pull", "lift", "carry")

#: The phases of putting a book back.
RETURN_PHASES = ("approach", "lower", "insert", "release", "swing_up", "retreat")


@dataclass(frozen=True, eq=False)
class ArmPlan:
    """A planned motion: arm trajectories by phase and the gripper widths it assumes.

    Attributes:
        phases: phase name -> trajectory (arm driver order); a phase without arm motion
            (the gripper opening, say) is absent.
        gripper_width_m: the opening the plan was made for.
        T_world_camera: the camera pose of the view the book was seen in.
        kind: "extraction" or "return".
    """

    phases: Mapping[str, JointTrajectory]
    gripper_width_m: float
    T_world_camera: FloatArray
    kind: str = "extraction"
    details: Mapping[str, Any] = field(default_factory=dict)

    def phase(self, name: str) -> JointTrajectory | None:
        return self.phases.get(name)


@dataclass(frozen=True, eq=False)
class ShelfPlace:
    """The board a plan works at, for the planner's collision model.

    Attributes:
        T_world_shelf: 4 x 4 pose of the board's shelf frame.
        length_m, depth_m: of the board; clearance_m: free height above it.
    """

    T_world_shelf: FloatArray
    length_m: float
    depth_m: float
    clearance_m: float


@runtime_checkable
class Planner(Protocol):
    """The kinematics the arm skills use (all poses 4 x 4, all lengths in m)."""

    @property
    def arm_joint_names(self) -> tuple[str, ...]:
        """The arm's joints in the order of every vector here (the arm driver's order)."""
        ...

    def camera_pose(self, base: Pose2D, q_arm: FloatArray) -> FloatArray:
        """T_world_camera for the base pose and the arm's joints."""
        ...

    def scan_pose(
        self,
        T_world_shelf: FloatArray,
        y_m: float,
        distance_m: float,
        base: Pose2D,
        q_arm: FloatArray,
    ) -> FloatArray:
        """Arm joints that put the camera ``distance_m`` in front of shelf y ``y_m``,
        parallel to the shelf frame, at the height where the laser crosses the spines."""
        ...

    def extraction(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: ShelfPlace,
    ) -> ArmPlan:
        """The paper's extraction of a book seen from ``T_world_camera``, from ``q_arm``."""
        ...

    def insertion(
        self,
        book: BookPose,
        T_world_camera: FloatArray,
        base: Pose2D,
        q_arm: FloatArray,
        *,
        margin_m: float,
        shelf: ShelfPlace,
    ) -> ArmPlan:
        """Putting the held book back where ``book`` was seen (joint 6 inserts it)."""
        ...

    def named_pose(self, name: str) -> FloatArray:
        """The arm's rest poses: "home" (tucked for driving), "carry" (holding a book)."""
        ...


def planner_for(robot: Any) -> Planner:
    """The run's kinematic model as a `Planner` (a `Planner` is returned as it is)."""
    if isinstance(robot, Planner):
        return robot
    if robot is None:
        from bookbot_bt.kinematics import Robot

        robot = Robot.load()
    from bookbot_bt.skills.support.kinematics import KinematicsPlanner

    return KinematicsPlanner(robot)
