"""Device drivers: interfaces, real implementations over serial and OpenCV, emulators, sim.

Skills import only `bookbot_bt.drivers.interfaces` and `bookbot_bt.drivers.errors`; the
runner builds the devices with `build_drivers` (`bookbot_bt.drivers.factory`,
docs/drivers.md), which imports each concrete driver only when a configuration names it.
"""

from bookbot_bt.drivers.errors import (
    ChecksumError,
    DriverError,
    DriverTimeout,
    HardwareFault,
    LimitError,
)
from bookbot_bt.drivers.factory import build_drivers
from bookbot_bt.drivers.interfaces import (
    Arm,
    Camera,
    DriverSet,
    Frame,
    GoalState,
    GoalStatus,
    Gripper,
    JointTrajectory,
    LaserProjector,
    MobileBase,
    Pose2D,
)

__all__ = [
    "Arm",
    "Camera",
    "ChecksumError",
    "DriverError",
    "DriverSet",
    "DriverTimeout",
    "Frame",
    "GoalState",
    "GoalStatus",
    "Gripper",
    "HardwareFault",
    "JointTrajectory",
    "LaserProjector",
    "LimitError",
    "MobileBase",
    "Pose2D",
    "build_drivers",
]
