"""The physics world: MuJoCo decides the contacts (docs/simulation.md, The two worlds).

Selected by ``sim: {world: physics}`` in the robot config; needs the ``physics`` extra
(``pip install 'bookbot-bt[physics]'``, the ``mujoco`` package).

```python
world = build_world(config.with_sim(world="physics"))   # a PhysicsWorld
world.step_to(2.0)
world.truth()                                           # the geometric world's shape
```
"""

from bookbot_bt.drivers.sim.physics.world import PhysicsWorld

__all__ = ["PhysicsWorld"]
