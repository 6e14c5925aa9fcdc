"""Perception: laser stripe -> 3-D points -> boundaries -> spine angles -> book poses.

Pure library code (numpy and OpenCV): data in, data out, no I/O besides loading files.
The contract is SENSOR.md:

```python
from bookbot_bt.perception import SensorModel, BookPose, locate_books
sensor = SensorModel.from_yaml("sensor.yaml")
books: list[BookPose] = locate_books(laser_image, sensor, scene_image=None)
```
The synthetic renderer of shelf frames lives in :mod:`bookbot_bt.perception.render`.
"""

from __future__ import annotations

from bookbot_bt.perception.errors import PerceptionError
from bookbot_bt.perception.locate import METHODS, Perception, analyse, locate_books
from bookbot_bt.perception.pose import BookPose
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.sensor_file import dump_sensor, load_sensor, parse_sensor

__all__ = [
    "METHODS",
    "BookPose",
    "Perception",
    "PerceptionError",
    "SensorModel",
    "analyse",
    "dump_sensor",
    "load_sensor",
    "locate_books",
    "parse_sensor",
]
