"""Calibration of the sensor: the camera from chessboards, the laser plane from flat boards.

The paper used the Matlab toolbox; OpenCV does it here. :func:`calibrate_camera` finds the
chessboard's inner corners (refined to sub-pixel), runs ``cv2.calibrateCamera`` and keeps
the per-image reprojection errors; images without the board are named, not used.
:func:`calibrate_laser` takes laser frames of a flat board perpendicular to the optical
axis at known distances, triangulates the stripe on the board (not on the old laser
plane) and fits the plane through all points; two distances at least.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.errors import PerceptionError
from bookbot_bt.perception.sensor import SensorModel
from bookbot_bt.perception.stripe import extract_stripe

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class CameraCalibration:
    """The result of a camera calibration.

    Attributes:
        camera_matrix: 3 x 3 intrinsics.
        dist_coeffs: OpenCV's five distortion coefficients.
        image_size: (width, height) px.
        rms_px: the overall rms reprojection error.
        per_image_px: (name, rms reprojection error) of each image used.
        rejected: names of the images where the board was not found.
    """

    camera_matrix: FloatArray
    dist_coeffs: FloatArray
    image_size: tuple[int, int]
    rms_px: float
    per_image_px: tuple[tuple[str, float], ...]
    rejected: tuple[str, ...]


@dataclass(frozen=True)
class LaserCalibration:
    """A fitted laser plane ``normal . X = offset_m`` in the camera frame.

    Attributes:
        normal: unit normal (z component positive).
        offset_m: plane offset.
        rms_m: rms distance of the stripe points to the plane.
        points: how many stripe points the fit used.
        baseline_m, tilt_rad: D and L when the plane has the projector form (normal in
            the x-z plane), else None.
    """

    normal: FloatArray
    offset_m: float
    rms_m: float
    points: int
    baseline_m: float | None
    tilt_rad: float | None


def board_points(board: tuple[int, int], square_m: float) -> FloatArray:
    """The chessboard's inner corners in its own frame, row by row; (cols * rows, 3)."""
    cols, rows = board
    grid = np.zeros((cols * rows, 3))
    grid[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square_m
    return grid


def find_corners(image: NDArray[np.uint8], board: tuple[int, int]) -> FloatArray | None:
    """Sub-pixel inner corners of the chessboard, or None where it is not found."""
    flags = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    found, corners = cv2.findChessboardCorners(image, board, flags=flags)
    if not found:
        return None
    criteria = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-4)
    refined = cv2.cornerSubPix(image, corners, (5, 5), (-1, -1), criteria)
    out: FloatArray = np.asarray(refined, np.float64).reshape(-1, 2)
    return out


def calibrate_camera(
    images: Sequence[tuple[str, NDArray[np.uint8]]],
    *,
    board: tuple[int, int] = (9, 6),
    square_m: float = 0.025,
) -> CameraCalibration:
    """Intrinsics and distortion from named grey chessboard images of one size."""
    if not images:
        raise PerceptionError("no images given")
    sizes = {img.shape for _, img in images}
    if len(sizes) != 1:
        raise PerceptionError(f"the images differ in size: {sorted(sizes)}")
    height, width = images[0][1].shape[:2]
    obj = board_points(board, square_m).astype(np.float32)
    object_points, image_points, used, rejected = [], [], [], []
    for name, image in images:
        corners = find_corners(image, board)
        if corners is None:
            rejected.append(name)
            continue
        object_points.append(obj)
        image_points.append(corners.astype(np.float32).reshape(-1, 1, 2))
        used.append(name)
    if len(used) < 3:
        raise PerceptionError(
            f"the {board[0]}x{board[1]} board was found in {len(used)} image(s); at least 3 "
            f"are needed (not found in: {', '.join(rejected) or 'none'})"
        )
    rms, K, dist, rvecs, tvecs = cv2.calibrateCamera(
        object_points, image_points, (width, height), None, None
    )
    per_image = []
    for name, o, p, r, t in zip(used, object_points, image_points, rvecs, tvecs, strict=True):
        projected, _ = cv2.projectPoints(o, r, t, K, dist)
        err = float(np.sqrt(np.mean(np.sum((projected - p).reshape(-1, 2) ** 2, axis=1))))
        per_image.append((name, err))
    return CameraCalibration(
        np.asarray(K, np.float64),
        np.asarray(dist, np.float64).ravel(),
        (width, height),
        float(rms),
        tuple(per_image),
        tuple(rejected),
    )


def calibrate_laser(
    sensor: SensorModel,
    frames: Sequence[tuple[str, NDArray[np.uint8], NDArray[np.uint8] | None, float]],
) -> LaserCalibration:
    """The laser plane from (name, laser frame, laser-off frame or None, board distance m).

    Each board stands perpendicular to the optical axis at its distance, so a stripe
    pixel's ray meets it at depth x = distance.
    """
    points = []
    distances = set()
    for name, laser, plain, distance in frames:
        if not distance > 0:
            raise PerceptionError(
                f"the board distance must be positive, got {distance}", source=name
            )
        stripe = extract_stripe(laser, sensor.threshold, plain)
        if len(stripe) < 20:
            raise PerceptionError("no laser stripe found on the board", source=name)
        rays = sensor.rays(sensor.undistort_pixels(np.column_stack([stripe.cols, stripe.rows])))
        inner = (stripe.cols > 5) & (stripe.cols < sensor.width - 6)
        points.append(rays[inner] * distance)
        distances.add(round(distance, 4))
    if len(distances) < 2:
        raise PerceptionError("the laser plane needs boards at two distances at least")
    pts = np.vstack(points)
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre, full_matrices=False)
    normal = vt[2] if vt[2][2] >= 0 else -vt[2]
    offset = float(normal @ centre)
    rms = float(np.sqrt(np.mean((pts @ normal - offset) ** 2)))
    baseline = tilt = None
    if abs(normal[1]) < 0.02:
        tilt = math.atan2(-normal[0], normal[2])
        baseline = -offset / math.cos(tilt)
    return LaserCalibration(normal, offset, rms, len(pts), baseline, tilt)


def with_camera(sensor: SensorModel, camera: CameraCalibration) -> SensorModel:
    """The sensor with a new camera model, its laser plane kept."""
    return SensorModel(
        camera.image_size,
        camera.camera_matrix,
        camera.dist_coeffs,
        sensor.laser_normal,
        sensor.laser_offset_m,
        sensor.threshold,
        sensor.baseline_m,
        sensor.tilt_rad,
        sensor.source,
    )


def with_laser(sensor: SensorModel, laser: LaserCalibration) -> SensorModel:
    """The sensor with a new laser plane, its camera kept."""
    return SensorModel(
        sensor.image_size,
        sensor.camera_matrix,
        sensor.dist_coeffs,
        laser.normal,
        laser.offset_m,
        sensor.threshold,
        laser.baseline_m,
        laser.tilt_rad,
        sensor.source,
    )
