"""The sensor model and its file: validation naming keys, triangulation round trips."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from bookbot_bt.perception import PerceptionError, SensorModel, dump_sensor, parse_sensor

GOOD: dict[str, Any] = {
    "camera": {
        "image_size": [512, 440],
        "camera_matrix": [[491.6, 0.0, 255.5], [0.0, 515.8, 219.5], [0.0, 0.0, 1.0]],
        "dist_coeffs": [-0.18, 0.05, 0.0005, -0.0003, 0.0],
    },
    "laser": {"baseline_m": 0.1, "tilt_deg": 20.0, "threshold": 200},
}


def _with(path: str, value: Any) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(yaml.safe_dump(GOOD))
    section, key = path.split(".")
    if value is None:
        del data[section][key]
    else:
        data[section][key] = value
    return data


@pytest.mark.parametrize(
    ("path", "value", "key"),
    [
        ("camera.image_size", None, "camera.image_size"),
        ("camera.image_size", [512], "camera.image_size"),
        ("camera.dist_coeffs", [0.1, "x", 0, 0, 0], "camera.dist_coeffs[1]"),
        ("camera.dist_coeffs", [0.1, 0.2, 0.3], "camera.dist_coeffs"),
        ("camera.camera_matrix", [[1, 0], [0, 1]], "camera.camera_matrix"),
        ("camera.lens", "wide", "camera.lens"),
        ("laser.threshold", "high", "laser.threshold"),
        ("laser.threshold", None, "laser.threshold"),
        ("laser.tilt_deg", None, "laser.tilt_deg"),
        ("laser.baseline_m", -0.1, "laser.baseline_m"),
        ("laser.colour", "red", "laser.colour"),
    ],
)
def test_bad_sensor_files_name_the_key(path: str, value: Any, key: str) -> None:
    with pytest.raises(PerceptionError) as info:
        parse_sensor(_with(path, value), source="s.yaml")
    assert info.value.key == key
    assert "s.yaml" in str(info.value) and key in str(info.value)


def test_a_file_that_is_missing_or_not_yaml_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(PerceptionError, match="cannot read"):
        SensorModel.from_yaml(tmp_path / "none.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera: [unclosed")
    with pytest.raises(PerceptionError, match=r"bad\.yaml"):
        SensorModel.from_yaml(bad)


def test_view_angles_give_the_papers_focal_lengths() -> None:
    data = _with("camera.camera_matrix", None)
    data["camera"]["view_angles_deg"] = [55.0, 46.0]
    sensor = parse_sensor(data)
    assert math.isclose(sensor.fx, 256 / math.tan(math.radians(27.5)))
    assert math.isclose(sensor.fy, 220 / math.tan(math.radians(23.0)))
    assert (sensor.cx, sensor.cy) == (255.5, 219.5)


def test_the_model_is_immutable_with_read_only_arrays(sensor: SensorModel) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        sensor.threshold = 10  # type: ignore[misc]
    for array in (sensor.camera_matrix, sensor.dist_coeffs, sensor.laser_normal):
        with pytest.raises(ValueError):
            array[0] = 1.0


def test_the_file_round_trips(sensor: SensorModel, tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(dump_sensor(sensor))
    again = SensorModel.from_yaml(path)
    assert np.allclose(again.camera_matrix, sensor.camera_matrix)
    assert np.allclose(again.dist_coeffs, sensor.dist_coeffs)
    assert np.allclose(again.laser_normal, sensor.laser_normal)
    assert math.isclose(again.laser_offset_m, sensor.laser_offset_m, abs_tol=1e-9)
    assert again.baseline_m is not None and math.isclose(again.baseline_m, 0.1)


def test_a_general_plane_is_accepted_and_written_as_a_plane() -> None:
    data = _with("laser.baseline_m", None)
    del data["laser"]["tilt_deg"]
    n = np.array([-0.3, 0.05, 0.95])
    data["laser"]["normal"] = n.tolist()
    data["laser"]["offset_m"] = -0.09
    sensor = parse_sensor(data)
    assert np.allclose(sensor.laser_normal, n / np.linalg.norm(n))
    assert "normal" in sensor.to_mapping()["laser"]


def test_triangulation_matches_the_papers_equations(sensor: SensorModel) -> None:
    rng = np.random.default_rng(0)
    uv = rng.uniform([0, 0], [511, 439], (200, 2))
    points = sensor.triangulate(uv)
    u, v = uv[:, 0] - sensor.cx, uv[:, 1] - sensor.cy
    x = 0.1 / (math.tan(math.radians(20)) + v / sensor.fy)
    ok = x > 0
    assert np.allclose(points[ok, 0], x[ok])
    assert np.allclose(points[ok, 1], -x[ok] * u[ok] / sensor.fx)
    assert np.allclose(points[ok, 2], -x[ok] * v[ok] / sensor.fy)


def test_point_to_pixel_to_point_round_trip(sensor: SensorModel) -> None:
    rng = np.random.default_rng(1)
    x = rng.uniform(0.15, 0.45, 300)
    y = rng.uniform(-0.15, 0.15, 300)
    n, d = sensor.laser_normal, sensor.laser_offset_m
    z = (d - n[0] * x - n[1] * y) / n[2]  # on the laser plane
    points = np.column_stack([x, y, z])
    rect = sensor.to_rectified(points)
    assert np.allclose(sensor.triangulate(rect), points, atol=1e-12)
    # through the lens model too: distorted pixels undistort back to the same points
    distorted = sensor.project(points)
    assert np.allclose(sensor.undistort_pixels(distorted), rect, atol=1e-6)
