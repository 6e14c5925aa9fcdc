"""`build_sim_drivers`: the five simulated devices over one world, from the robot config."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

from bookbot_bt.drivers.interfaces import DriverSet
from bookbot_bt.drivers.sim.settings import SimSettings

if TYPE_CHECKING:
    from bookbot_bt.clock import Clock
    from bookbot_bt.config import RobotConfig
    from bookbot_bt.drivers.sim.world import SimWorld


def build_world(config: RobotConfig, *, robot: Any = None, sensor: Any = None) -> SimWorld:
    """The simulated world of a robot config (its ``sim`` section, library, robot, sensor).

    ``sim.world: physics`` gives the MuJoCo world (`drivers.sim.physics.PhysicsWorld`), which
    has the same face as the geometric `SimWorld`.

    Raises:
        ConfigError: a bad ``sim`` key, library map, robot description or sensor file.
    """
    from bookbot_bt.drivers.sim.world import SimWorld
    from bookbot_bt.kinematics import Robot
    from bookbot_bt.library import LibraryMap
    from bookbot_bt.perception import SensorModel

    settings = SimSettings.from_mapping(config.sim, source=config.source)
    library = LibraryMap.load(config.library_path)
    if robot is None:
        robot = Robot.load(config.robot_description_path)
    if sensor is None:
        sensor = SensorModel.from_yaml(config.sensor_path)
    if settings.world == "physics":
        from bookbot_bt.drivers.sim.physics import PhysicsWorld

        # the same face as SimWorld (every attribute the drivers and benchmarks use)
        return cast("SimWorld", PhysicsWorld(library, settings, robot, sensor=sensor))
    return SimWorld(library, settings, robot, sensor=sensor)


def build_sim_drivers(config: RobotConfig, clock: Clock) -> DriverSet:
    """The robot's devices, all simulated over one world stepped by ``drivers.step(now_s)``.

    The world starts at the clock's present time; the runner advances it once per tick.
    """
    world = build_world(config)
    world.now_s = clock.now()
    return DriverSet(
        base=world.base,
        arm=world.arm,
        gripper=world.gripper,
        camera=world.camera,
        laser=world.laser,
        simulated=True,
        world=world,
    )
