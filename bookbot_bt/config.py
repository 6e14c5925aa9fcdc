"""The robot configuration (``robot.yaml``): which device is where, and the data files.

```yaml
devices:                      # each: a URL and the driver's own parameters
  base:    {url: "sim://"}
  arm:     {url: "sim://"}
  gripper: {url: "sim://"}
  camera:  {url: "sim://"}
  laser:   {url: "sim://"}
sensor: sensor.yaml           # the sensor description (SENSOR.md); default: shipped
robot_description: robot.urdf # default: shipped
library: library.yaml         # the library map; default: shipped
sim: {seed: 0}                # the simulation's own settings (sim:// devices only)
```
Relative paths are relative to the config file. This module checks the top level; each
driver checks its own section and names the key (``devices.arm.joints.j1.id``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from bookbot_bt.errors import ConfigError

DATA_DIR = Path(__file__).resolve().parent / "data"
DEVICE_NAMES = ("base", "arm", "gripper", "camera", "laser")
TOP_KEYS = ("devices", "sensor", "robot_description", "library", "sim")


@dataclass(frozen=True)
class DeviceConfig:
    """One device: its URL and the driver's parameters (checked by the driver)."""

    name: str
    url: str
    params: Mapping[str, Any] = field(default_factory=dict)

    @property
    def scheme(self) -> str:
        return self.url.split("://", 1)[0] if "://" in self.url else ""


@dataclass(frozen=True)
class RobotConfig:
    """A validated robot configuration."""

    devices: Mapping[str, DeviceConfig]
    sensor_path: Path
    robot_description_path: Path
    library_path: Path
    sim: Mapping[str, Any]
    source: str = "<default>"

    @property
    def simulated(self) -> bool:
        return any(device.scheme == "sim" for device in self.devices.values())

    def with_sim(self, **overrides: Any) -> RobotConfig:
        """A copy whose ``sim`` section has ``overrides`` applied (``seed=...``)."""
        sim = {**self.sim, **overrides}
        return RobotConfig(
            self.devices,
            self.sensor_path,
            self.robot_description_path,
            self.library_path,
            sim,
            self.source,
        )


def default_config_path() -> Path:
    """The shipped configuration: every device simulated."""
    return DATA_DIR / "robot.yaml"


def load_config(path: str | Path | None = None) -> RobotConfig:
    """Read and check a robot configuration; None reads the shipped simulated robot."""
    file = Path(path) if path is not None else default_config_path()
    source = str(file)
    try:
        data = yaml.safe_load(file.read_text())
    except OSError as error:
        raise ConfigError(f"cannot read: {error.strerror}", source=source) from error
    except UnicodeDecodeError as error:
        bad = error.object[error.start : error.start + 1].hex()
        message = f"not UTF-8 text: byte 0x{bad} at offset {error.start}"
        raise ConfigError(message, source=source) from error
    except yaml.YAMLError as error:
        raise ConfigError(f"not valid YAML: {error}", source=source) from error
    return parse_config(data, source=source, base_dir=file.parent)


def parse_config(data: Any, *, source: str, base_dir: Path) -> RobotConfig:
    """Check the top level of a configuration mapping and resolve its paths."""
    if not isinstance(data, Mapping):
        raise ConfigError("the configuration must be a mapping", source=source)
    unknown = sorted(set(data) - set(TOP_KEYS))
    if unknown:
        raise ConfigError(
            f"unknown key (expected one of {', '.join(TOP_KEYS)})", source=source, key=unknown[0]
        )
    raw_devices = data.get("devices")
    if not isinstance(raw_devices, Mapping):
        raise ConfigError("missing or not a mapping", source=source, key="devices")
    devices: dict[str, DeviceConfig] = {}
    for name in raw_devices:
        if name not in DEVICE_NAMES:
            raise ConfigError(
                f"unknown device (expected {', '.join(DEVICE_NAMES)})",
                source=source,
                key=f"devices.{name}",
            )
    for name in DEVICE_NAMES:
        section = raw_devices.get(name)
        if not isinstance(section, Mapping):
            raise ConfigError("missing or not a mapping", source=source, key=f"devices.{name}")
        url = section.get("url")
        if not isinstance(url, str) or "://" not in url:
            raise ConfigError(
                "missing or not a URL such as sim:// or serial:///dev/ttyUSB0",
                source=source,
                key=f"devices.{name}.url",
            )
        params = {key: value for key, value in section.items() if key != "url"}
        devices[name] = DeviceConfig(name, url, params)

    def path_of(key: str, default: str) -> Path:
        value = data.get(key, None)
        if value is None:
            return DATA_DIR / default
        if not isinstance(value, str):
            raise ConfigError("expected a file path", source=source, key=key)
        resolved = (base_dir / value).resolve()
        if not resolved.is_file():
            raise ConfigError(f"no such file: {resolved}", source=source, key=key)
        return resolved

    sim = data.get("sim", {}) or {}
    if not isinstance(sim, Mapping):
        raise ConfigError("expected a mapping", source=source, key="sim")
    return RobotConfig(
        devices=devices,
        sensor_path=path_of("sensor", "sensor.yaml"),
        robot_description_path=path_of("robot_description", "robot.urdf"),
        library_path=path_of("library", "library.yaml"),
        sim=dict(sim),
        source=source,
    )
