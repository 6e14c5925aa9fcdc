"""The laser-slit range sensor (SENSOR.md): camera model, laser plane, triangulation.

A :class:`SensorModel` exists only fully loaded: its constructor checks every value and
precomputes the undistortion maps once. Frames (SENSOR.md): camera frame C with x forward
along the optical axis, y to the left, z up; pixels (col, row) from the top-left pixel's
centre. The laser sheet is the plane ``normal . X = offset_m`` in C; a projector D below
the camera tilted L up toward the axis has ``normal = (-sin L, 0, cos L)`` and
``offset_m = -D cos L``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.errors import PerceptionError

FloatArray = NDArray[np.float64]
_T = TypeVar("_T")


def _frozen(array: Any, dtype: Any = np.float64) -> Any:
    out = np.array(array, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class SensorModel:
    """A calibrated camera and laser plane, immutable, with precomputed undistortion maps.

    Attributes:
        image_size: (width, height) in px.
        camera_matrix: 3 x 3 intrinsic matrix (fx, fy, cx, cy), read-only.
        dist_coeffs: OpenCV distortion coefficients, read-only.
        laser_normal: unit normal of the laser plane in the camera frame, read-only.
        laser_offset_m: offset d of the laser plane ``normal . X = d`` in m.
        threshold: grey level that separates the stripe.
        baseline_m: D when the plane is of the projector form, else None.
        tilt_rad: L when the plane is of the projector form, else None.
        source: the file the model came from, for messages.
    """

    image_size: tuple[int, int]
    camera_matrix: FloatArray
    dist_coeffs: FloatArray
    laser_normal: FloatArray
    laser_offset_m: float
    threshold: int = 200
    baseline_m: float | None = None
    tilt_rad: float | None = None
    source: str = "<memory>"
    _maps: tuple[Any, Any] = field(init=False, repr=False)
    _cache: dict[str, Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        K = np.asarray(self.camera_matrix, dtype=np.float64)
        if K.shape != (3, 3) or not np.all(np.isfinite(K)) or K[0, 0] <= 0 or K[1, 1] <= 0:
            raise PerceptionError(
                "expected a 3 x 3 matrix with positive fx, fy",
                source=self.source,
                key="camera.camera_matrix",
            )
        dist = np.asarray(self.dist_coeffs, dtype=np.float64).ravel()
        if dist.size not in (4, 5, 8, 12, 14) or not np.all(np.isfinite(dist)):
            raise PerceptionError(
                "expected 4, 5, 8, 12 or 14 finite numbers",
                source=self.source,
                key="camera.dist_coeffs",
            )
        normal = np.asarray(self.laser_normal, dtype=np.float64).ravel()
        norm = float(np.linalg.norm(normal)) if normal.size == 3 else 0.0
        if normal.size != 3 or not math.isfinite(norm) or norm < 1e-9:
            raise PerceptionError(
                "expected a non-zero 3-vector", source=self.source, key="laser.normal"
            )
        width, height = (int(v) for v in self.image_size)
        if width < 8 or height < 8:
            raise PerceptionError(
                "expected [width, height] of at least 8 px",
                source=self.source,
                key="camera.image_size",
            )
        object.__setattr__(self, "image_size", (width, height))
        object.__setattr__(self, "camera_matrix", _frozen(K))
        object.__setattr__(self, "dist_coeffs", _frozen(dist))
        object.__setattr__(self, "laser_normal", _frozen(normal / norm))
        object.__setattr__(self, "laser_offset_m", float(self.laser_offset_m) / norm)
        maps = cv2.initUndistortRectifyMap(K, dist, None, K, (width, height), cv2.CV_16SC2)
        object.__setattr__(self, "_maps", maps)
        object.__setattr__(self, "_cache", {})

    # ----------------------------------------------------------------- constructors
    @classmethod
    def from_projector(
        cls,
        camera_matrix: Any,
        dist_coeffs: Any,
        *,
        image_size: tuple[int, int] = (512, 440),
        baseline_m: float = 0.10,
        tilt_rad: float = math.radians(20.0),
        threshold: int = 200,
        source: str = "<memory>",
    ) -> SensorModel:
        """A sensor whose projector sits ``baseline_m`` below the camera, tilted up."""
        normal = np.array([-math.sin(tilt_rad), 0.0, math.cos(tilt_rad)])
        return cls(
            image_size,
            camera_matrix,
            dist_coeffs,
            normal,
            -baseline_m * math.cos(tilt_rad),
            threshold,
            baseline_m,
            tilt_rad,
            source,
        )

    @classmethod
    def from_yaml(cls, path: str | Path) -> SensorModel:
        """Load and check a sensor description file (SENSOR.md)."""
        from bookbot_bt.perception.sensor_file import load_sensor

        return load_sensor(path)

    def to_mapping(self) -> dict[str, Any]:
        """The sensor file's content (SENSOR.md form) as plain Python data."""
        from bookbot_bt.perception.sensor_file import sensor_to_mapping

        return sensor_to_mapping(self)

    # ----------------------------------------------------------------- properties
    @property
    def width(self) -> int:
        return self.image_size[0]

    @property
    def height(self) -> int:
        return self.image_size[1]

    @property
    def fx(self) -> float:
        return float(self.camera_matrix[0, 0])

    @property
    def fy(self) -> float:
        return float(self.camera_matrix[1, 1])

    @property
    def cx(self) -> float:
        return float(self.camera_matrix[0, 2])

    @property
    def cy(self) -> float:
        return float(self.camera_matrix[1, 2])

    @property
    def projector_origin(self) -> FloatArray:
        """The projector's position in C: (0, 0, -D) moved onto the laser plane."""
        depth = self.baseline_m if self.baseline_m is not None else 0.10
        p0 = np.array([0.0, 0.0, -depth])
        n = self.laser_normal
        out: FloatArray = p0 - (float(n @ p0) - self.laser_offset_m) * n
        return out

    # ----------------------------------------------------------------- image maps
    def undistort(self, image: NDArray[Any]) -> NDArray[Any]:
        """The rectified image (same camera matrix), by the precomputed maps."""
        out: NDArray[Any] = cv2.remap(image, self._maps[0], self._maps[1], cv2.INTER_LINEAR)
        return out

    def undistort_rows(self, image: NDArray[Any], row0: int, row1: int) -> NDArray[Any]:
        """Rows ``row0:row1`` of the rectified image only (the same maps, a band of them)."""
        row0, row1 = max(int(row0), 0), min(int(row1), self.height)
        if row1 <= row0:
            return np.zeros((0, self.width), dtype=image.dtype)
        out: NDArray[Any] = cv2.remap(
            image, self._maps[0][row0:row1], self._maps[1][row0:row1], cv2.INTER_LINEAR
        )
        return out

    def undistort_border_columns(
        self, image: NDArray[Any], row0: int, row1: int, pad_px: int
    ) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """Rows ``row0:row1`` of the rectified image's ``pad_px`` columns left of column 0
        and right of the last column (float32, NaN where they fall outside the distorted
        frame, at least one pixel in): barrel distortion pulls the frame's border columns
        outside the rectified image of the frame's size, and these strips hold them."""
        pad = int(pad_px)

        def build() -> tuple[NDArray[np.float32], NDArray[np.float32]]:
            K = np.array(self.camera_matrix, np.float64)
            K[0, 2] += pad
            size = (self.width + 2 * pad, self.height)
            mx, my = cv2.initUndistortRectifyMap(
                np.asarray(self.camera_matrix),
                np.asarray(self.dist_coeffs),
                None,
                K,
                size,
                cv2.CV_32FC1,
            )
            cols = np.r_[0:pad, self.width + pad : self.width + 2 * pad]
            out_x = np.ascontiguousarray(mx[:, cols], np.float32)
            out_y = np.ascontiguousarray(my[:, cols], np.float32)
            return out_x, out_y

        mx, my = self.cached(f"border_columns_{pad}", build)
        row0, row1 = max(int(row0), 0), min(int(row1), self.height)
        if row1 <= row0 or pad <= 0:
            empty = np.zeros((max(row1 - row0, 0), max(pad, 0)), np.float32)
            return empty, empty.copy()
        bx, by = mx[row0:row1], my[row0:row1]
        strips = cv2.remap(image, bx, by, cv2.INTER_LINEAR).astype(np.float32)
        inside = (bx >= 1) & (bx <= self.width - 2) & (by >= 1) & (by <= self.height - 2)
        strips[~inside] = np.nan
        return strips[:, :pad], strips[:, pad:]

    def rectified_valid(self) -> NDArray[np.bool_]:
        """Which rectified pixels come from inside the distorted frame (the rest of the
        rectified image is fill), at least one pixel in; read-only, built once."""

        def build() -> NDArray[np.bool_]:
            ones = np.full((self.height, self.width), 255, np.uint8)
            inside = cv2.erode(ones, np.ones((3, 3), np.uint8), borderValue=0)
            mask: NDArray[np.bool_] = np.asarray(self.undistort(inside) == 255)
            mask.setflags(write=False)
            return mask

        return self.cached("rectified_valid", build)

    def undistort_pixels(self, pixels: Any) -> FloatArray:
        """Rectified (col, row) of distorted pixels; shape (N, 2)."""
        pts = np.asarray(pixels, dtype=np.float64).reshape(-1, 1, 2)
        if pts.shape[0] == 0:
            return np.zeros((0, 2))
        out = cv2.undistortPoints(
            pts,
            self.camera_matrix,
            self.dist_coeffs,
            P=self.camera_matrix,
            criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 1e-10),
        )
        result: FloatArray = out.reshape(-1, 2).astype(np.float64)
        return result

    def distort_pixels(self, pixels: Any) -> FloatArray:
        """Distorted (col, row) of rectified pixels; shape (N, 2)."""
        uv = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
        rays = np.column_stack(
            [np.ones(len(uv)), -(uv[:, 0] - self.cx) / self.fx, -(uv[:, 1] - self.cy) / self.fy]
        )
        return self.project(rays)

    def pixel_rays(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """Per distorted pixel, the ray ``(1, a, b)`` in C; returns a, b as (h, w) arrays."""
        cached = self._cache.get("rays")
        if cached is None:
            cols, rows = np.meshgrid(np.arange(self.width), np.arange(self.height))
            grid = np.column_stack([cols.ravel(), rows.ravel()]).astype(np.float64)
            rect = self.undistort_pixels(grid)
            a = (-(rect[:, 0] - self.cx) / self.fx).reshape(self.height, self.width)
            b = (-(rect[:, 1] - self.cy) / self.fy).reshape(self.height, self.width)
            cached = (_frozen(a, np.float32), _frozen(b, np.float32))
            self._cache["rays"] = cached
        return cached

    def cached(self, key: str, build: Callable[[], _T]) -> _T:
        """A value derived from this (immutable) model, built once on first use."""
        if key not in self._cache:
            self._cache[key] = build()
        value: _T = self._cache[key]
        return value

    # ----------------------------------------------------------------- geometry
    def rays(self, rect_pixels: Any) -> FloatArray:
        """Rays ``(1, -(col - cx)/fx, -(row - cy)/fy)`` of rectified pixels; (N, 3)."""
        uv = np.asarray(rect_pixels, dtype=np.float64).reshape(-1, 2)
        k = self.camera_matrix
        out: FloatArray = np.empty((len(uv), 3))
        out[:, 0] = 1.0
        np.divide(-(uv[:, 0] - k[0, 2]), k[0, 0], out=out[:, 1])
        np.divide(-(uv[:, 1] - k[1, 2]), k[1, 1], out=out[:, 2])
        return out

    def triangulate(self, rect_pixels: Any) -> FloatArray:
        """3-D points in C where the rays of rectified pixels meet the laser plane; (N, 3).

        For the projector form this is SENSOR.md's ``x = D / (tan L + v / fy)``,
        ``y = -x u / fx``, ``z = -x v / fy``. Rays parallel to the plane give NaN.
        """
        rays = self.rays(rect_pixels)
        denom = rays @ self.laser_normal
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(np.abs(denom) > 1e-12, self.laser_offset_m / denom, np.nan)
        scale = np.where(scale > 0, scale, np.nan)
        out: FloatArray = rays * scale[:, None]
        return out

    def to_rectified(self, points: Any) -> FloatArray:
        """Rectified (col, row) of 3-D points in C (x > 0); (N, 2)."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        k = self.camera_matrix
        out: FloatArray = np.empty((len(p), 2))
        with np.errstate(divide="ignore", invalid="ignore"):
            np.subtract(k[0, 2], k[0, 0] * p[:, 1] / p[:, 0], out=out[:, 0])
            np.subtract(k[1, 2], k[1, 1] * p[:, 2] / p[:, 0], out=out[:, 1])
        return out

    def project(self, points: Any) -> FloatArray:
        """Distorted (col, row) of 3-D points in C (x > 0), by OpenCV's lens model; (N, 2)."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if len(p) == 0:
            return np.zeros((0, 2))
        cv_points = np.column_stack([-p[:, 1], -p[:, 2], p[:, 0]])
        out, _ = cv2.projectPoints(
            cv_points, np.zeros(3), np.zeros(3), self.camera_matrix, self.dist_coeffs
        )
        result: FloatArray = out.reshape(-1, 2).astype(np.float64)
        return result

    def lean_from_slope(self, dcol_drow: Any) -> Any:
        """Physical lean (rad) of a spine edge with rectified slope d col / d row."""
        return np.arctan(np.asarray(dcol_drow) * self.fy / self.fx)
