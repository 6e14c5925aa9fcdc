"""Reading and writing the sensor description file (SENSOR.md's YAML form).

```yaml
camera:
  image_size: [512, 440]                 # width, height in px
  camera_matrix: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]   # or view_angles_deg: [55, 46]
  dist_coeffs: [k1, k2, p1, p2, k3]
laser:
  baseline_m: 0.10                       # D     } the projector form, or
  tilt_deg: 20.0                         # L     }
  normal: [nx, ny, nz]                   # the general plane normal . X = offset_m
  offset_m: d                            #       (wins over D and L when both are given)
  threshold: 200
```
Unknown keys, missing keys and wrong types raise :class:`PerceptionError` naming the key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from bookbot_bt.perception.errors import PerceptionError
from bookbot_bt.perception.sensor import SensorModel

CAMERA_KEYS = ("image_size", "camera_matrix", "view_angles_deg", "dist_coeffs")
LASER_KEYS = ("baseline_m", "tilt_deg", "normal", "offset_m", "threshold")
#: The largest image side a sensor file may declare (px).
MAX_IMAGE_SIDE_PX = 16384


def load_sensor(path: str | Path) -> SensorModel:
    """Read and check a sensor file."""
    source = str(path)
    try:
        text = Path(path).read_text()
    except OSError as error:
        raise PerceptionError(f"cannot read: {error.strerror}", source=source) from error
    except UnicodeDecodeError as error:
        bad = error.object[error.start : error.start + 1].hex()
        message = f"not UTF-8 text: byte 0x{bad} at offset {error.start}"
        raise PerceptionError(message, source=source) from error
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise PerceptionError(f"not valid YAML: {error}", source=source) from error
    return parse_sensor(data, source=source)


def _number(value: Any, source: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PerceptionError(f"expected a number, got {value!r}", source=source, key=key)
    return float(value)


def _numbers(value: Any, source: str, key: str, sizes: tuple[int, ...]) -> list[float]:
    if not isinstance(value, (list, tuple)) or len(value) not in sizes:
        wanted = " or ".join(str(s) for s in sizes)
        raise PerceptionError(f"expected a list of {wanted} numbers", source=source, key=key)
    return [_number(v, source, f"{key}[{i}]") for i, v in enumerate(value)]


def _section(data: Mapping[str, Any], name: str, keys: tuple[str, ...], source: str) -> Any:
    section = data.get(name)
    if not isinstance(section, Mapping):
        raise PerceptionError("missing or not a mapping", source=source, key=name)
    for key in section:
        if key not in keys:
            raise PerceptionError(
                f"unknown key (expected one of {', '.join(keys)})",
                source=source,
                key=f"{name}.{key}",
            )
    return section


def _check_camera_matrix(K: Any, source: str) -> None:
    """A pinhole matrix [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0 (invertible)."""
    pinhole = K[1, 0] == 0 and K[2, 0] == 0 and K[2, 1] == 0 and K[2, 2] == 1
    if not pinhole or not (K[0, 0] > 0 and K[1, 1] > 0):
        raise PerceptionError(
            "expected a pinhole matrix [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0 "
            f"(this one is {'singular' if abs(np.linalg.det(K)) < 1e-12 else 'not of that form'})",
            source=source,
            key="camera.camera_matrix",
        )


def parse_sensor(data: Any, *, source: str = "<memory>") -> SensorModel:
    """Check a sensor mapping and build the model."""
    if not isinstance(data, Mapping):
        raise PerceptionError("the sensor file must be a mapping", source=source)
    for key in data:
        if key not in ("camera", "laser"):
            raise PerceptionError("unknown key (expected camera, laser)", source=source, key=key)
    camera = _section(data, "camera", CAMERA_KEYS, source)
    laser = _section(data, "laser", LASER_KEYS, source)

    if "image_size" not in camera:
        raise PerceptionError("missing", source=source, key="camera.image_size")
    size = _numbers(camera["image_size"], source, "camera.image_size", (2,))
    if any(s != int(s) or not 8 <= s <= MAX_IMAGE_SIDE_PX for s in size):
        raise PerceptionError(
            f"expected two whole numbers in 8..{MAX_IMAGE_SIDE_PX}",
            source=source,
            key="camera.image_size",
        )
    width, height = int(size[0]), int(size[1])
    if ("camera_matrix" in camera) == ("view_angles_deg" in camera):
        raise PerceptionError(
            "give exactly one of camera_matrix and view_angles_deg",
            source=source,
            key="camera.camera_matrix",
        )
    if "camera_matrix" in camera:
        rows = camera["camera_matrix"]
        if not isinstance(rows, (list, tuple)) or len(rows) != 3:
            raise PerceptionError(
                "expected 3 rows of 3 numbers", source=source, key="camera.camera_matrix"
            )
        K = np.array(
            [_numbers(r, source, f"camera.camera_matrix[{i}]", (3,)) for i, r in enumerate(rows)]
        )
    else:
        angles = _numbers(camera["view_angles_deg"], source, "camera.view_angles_deg", (2,))
        if not all(0 < a < 180 for a in angles):
            raise PerceptionError(
                "expected angles between 0 and 180 deg", source=source, key="camera.view_angles_deg"
            )
        fx = width / 2 / math.tan(math.radians(angles[0]) / 2)
        fy = height / 2 / math.tan(math.radians(angles[1]) / 2)
        K = np.array([[fx, 0, (width - 1) / 2], [0, fy, (height - 1) / 2], [0, 0, 1]])
    _check_camera_matrix(K, source)
    if "dist_coeffs" not in camera:
        raise PerceptionError("missing", source=source, key="camera.dist_coeffs")
    dist = _numbers(camera["dist_coeffs"], source, "camera.dist_coeffs", (4, 5, 8, 12, 14))

    if "threshold" not in laser:
        raise PerceptionError("missing", source=source, key="laser.threshold")
    threshold = _number(laser["threshold"], source, "laser.threshold")
    if threshold != int(threshold) or not 0 < threshold < 255:
        raise PerceptionError(
            "expected a whole grey level between 1 and 254", source=source, key="laser.threshold"
        )
    baseline = tilt = None
    if "baseline_m" in laser or "tilt_deg" in laser:
        for key in ("baseline_m", "tilt_deg"):
            if key not in laser:
                raise PerceptionError(
                    "missing (D and L go together)", source=source, key=f"laser.{key}"
                )
        baseline = _number(laser["baseline_m"], source, "laser.baseline_m")
        tilt = math.radians(_number(laser["tilt_deg"], source, "laser.tilt_deg"))
        if baseline <= 0:
            raise PerceptionError(
                "expected a positive length", source=source, key="laser.baseline_m"
            )
    if "normal" in laser or "offset_m" in laser:
        for key in ("normal", "offset_m"):
            if key not in laser:
                raise PerceptionError(
                    "missing (normal and offset_m go together)", source=source, key=f"laser.{key}"
                )
        normal = np.array(_numbers(laser["normal"], source, "laser.normal", (3,)))
        offset = _number(laser["offset_m"], source, "laser.offset_m")
        if not float(np.linalg.norm(normal)) > 1e-9:
            raise PerceptionError("the plane normal is zero", source=source, key="laser.normal")
    elif baseline is not None and tilt is not None:
        normal = np.array([-math.sin(tilt), 0.0, math.cos(tilt)])
        offset = -baseline * math.cos(tilt)
    else:
        raise PerceptionError(
            "missing: give baseline_m and tilt_deg, or normal and offset_m",
            source=source,
            key="laser.baseline_m",
        )
    return SensorModel(
        (width, height), K, np.array(dist), normal, offset, int(threshold), baseline, tilt, source
    )


def sensor_to_mapping(sensor: SensorModel) -> dict[str, Any]:
    """The SENSOR.md mapping of a model.

    The plane is written as D and L when it has that form exactly; otherwise as normal and
    offset, with D and L beside them when it nearly has (they are then informative: the
    plane wins when the file is read).
    """
    K = sensor.camera_matrix
    laser: dict[str, Any] = {}
    n, d = sensor.laser_normal, sensor.laser_offset_m
    tilt = math.atan2(-n[0], n[2])
    baseline = -d / math.cos(tilt) if abs(math.cos(tilt)) > 1e-9 else 0.0
    exact = abs(n[1]) < 1e-9 and n[2] > 0 and baseline > 0
    near = abs(n[1]) < 0.02 and n[2] > 0 and baseline > 0
    if near:  # D and L, exactly or as the closest projector form of a calibrated plane
        laser["baseline_m"] = round(float(baseline), 7)
        laser["tilt_deg"] = round(math.degrees(tilt), 5)
    if not exact:
        laser["normal"] = [round(float(v), 8) for v in n]
        laser["offset_m"] = round(float(d), 8)
    laser["threshold"] = int(sensor.threshold)
    return {
        "camera": {
            "image_size": [sensor.width, sensor.height],
            "camera_matrix": [[round(float(v), 4) for v in row] for row in K],
            "dist_coeffs": [round(float(v), 7) for v in sensor.dist_coeffs],
        },
        "laser": laser,
    }


def dump_sensor(sensor: SensorModel) -> str:
    """The sensor file's YAML text."""
    return yaml.safe_dump(sensor.to_mapping(), sort_keys=False, default_flow_style=None)
