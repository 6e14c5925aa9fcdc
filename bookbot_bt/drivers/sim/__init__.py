"""The simulated library and robot behind the driver interfaces (docs/simulation.md).

```python
drivers = build_sim_drivers(config, clock)     # a DriverSet with simulated=True
drivers.step(clock.now())                      # advances drivers.world (a SimWorld)
truth = drivers.world.truth()                  # where every book really is
```
"""

from bookbot_bt.drivers.sim.build import build_sim_drivers, build_world
from bookbot_bt.drivers.sim.settings import SimSettings
from bookbot_bt.drivers.sim.truth import BookTruth, WorldTruth
from bookbot_bt.drivers.sim.world import SimWorld

__all__ = [
    "BookTruth",
    "SimSettings",
    "SimWorld",
    "WorldTruth",
    "build_sim_drivers",
    "build_world",
]
