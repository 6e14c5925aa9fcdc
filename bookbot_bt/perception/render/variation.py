"""Seeded, frozen randomisation of how a frame pair is taken: `RenderVariation`.

The factors of a shelf and its frames (``FACTORS``, each with its range) split in three:

- frame factors (this module): exposure, stripe, ghosts, blur, lighting, noise and
  calibration error; :meth:`RenderVariation.sample` draws them, :meth:`render` applies
  them to any :class:`ShelfScene`;
- book looks (:mod:`.looks`): black, white, glossy and patterned spines, titles;
- shelf geometry (:mod:`.varied`): spine profiles, seams, gaps, leans, fill, the board's
  ends, thin and thick books.

```python
rng = np.random.default_rng(seed)
variation = RenderVariation.sample(rng, factors=("exposure", "noise"))  # or FACTORS
laser, plain = variation.render(scene, T_shelf_camera, sensor, rng)
truths = variation.ground_truth(scene, T_shelf_camera, sensor)
```
A factor left out keeps its nominal value (``RenderVariation()`` is the plain renderer).
Calibration error renders with a *true* sensor that differs from the nominal one the
perception is given (its camera matrix by up to 1 %, its laser plane by up to 0.3 deg);
the ground truth is then that of the true sensor.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.render.frames import render_pair
from bookbot_bt.perception.render.scene import ShelfScene
from bookbot_bt.perception.render.shading import RenderOptions
from bookbot_bt.perception.render.truth import BookTruth, ground_truth
from bookbot_bt.perception.sensor import SensorModel

#: Every factor and what it varies (the benchmark reports one row per factor).
FACTORS: dict[str, str] = {
    "profile": "spine edges square (0-1 mm), rounded (2-6 mm) or a sharp box (0 mm)",
    "seams": "neighbours touching at one depth, grooves 0-3 mm deep, worn cover edges",
    "gaps": "gaps between neighbours of 0 to 10 mm",
    "leans": "books leaning up to 30 deg, resting on a neighbour",
    "fill": "a board filled to 100 %, no gaps",
    "ends": "books against the board's side panels, the view at the board's end",
    "sizes": "books from thin (6 mm) to thick (70 mm)",
    "appearance": "black, white, glossy and patterned spines",
    "titles": "given titles along spines, prints running across seams",
    "exposure": "exposure from dark to nearly saturated covers (an auto-exposure's cap)",
    "stripe": "stripe 1 to 6 px wide, blooming, speckle, strength",
    "ghosts": "ghost reflections of the stripe",
    "blur": "motion blur of 1 to 2 px, lens blur",
    "lighting": "room light from other directions, gradients, vignetting",
    "noise": "read noise of 1 to 6 grey levels, shot noise",
    "calibration": "camera matrix off by up to 1 %, laser plane by up to 0.3 deg",
}
FRAME_FACTORS = ("exposure", "stripe", "ghosts", "blur", "lighting", "noise", "calibration")
#: The grey level the brightest cover reaches at most (facing the room light).
MAX_COVER_LEVEL = 248.0
#: The size of one pixel on a spine 0.25 m away (fx of the paper's lens), m.
PIXEL_AT_SPINE_M = 0.25 / 491.6


def check_factors(factors: Iterable[str]) -> frozenset[str]:
    """The factors as a set; an unknown name is a ValueError naming it."""
    out = frozenset(factors)
    unknown = sorted(out - set(FACTORS))
    if unknown:
        raise ValueError(
            f"unknown variation factor(s) {unknown} (expected some of {list(FACTORS)})"
        )
    return out


def _rotation(axis: NDArray[np.float64], angle: float) -> NDArray[np.float64]:
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    out: NDArray[np.float64] = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    return out


@dataclass(frozen=True)
class RenderVariation:
    """How one frame pair is taken: its render options and the sensor's true calibration.

    Attributes:
        options: exposure, stripe, ghost, blur, lighting and noise of the frames.
        camera_scale: true fx and fy over the nominal ones.
        principal_shift_px: true (cx, cy) minus the nominal ones.
        laser_tilt_error_rad: the true laser plane's extra tilt about the camera's y axis.
        laser_roll_error_rad: its extra roll about the projector's forward axis.
        factors: the factors this variation was drawn with.
    """

    options: RenderOptions = dataclasses.field(default_factory=RenderOptions)
    camera_scale: tuple[float, float] = (1.0, 1.0)
    principal_shift_px: tuple[float, float] = (0.0, 0.0)
    laser_tilt_error_rad: float = 0.0
    laser_roll_error_rad: float = 0.0
    factors: frozenset[str] = frozenset()

    @classmethod
    def sample(
        cls, rng: np.random.Generator, factors: Iterable[str] = tuple(FACTORS)
    ) -> RenderVariation:
        """A variation with the frame factors among ``factors`` drawn from their ranges
        (the others nominal). The draws do not depend on which factors are on, so a
        factor's row and the all-factors mix see the same values for it."""
        on = check_factors(factors)
        u = rng.uniform
        draws: dict[str, Any] = {
            "exposure": math.exp(u(math.log(0.45), math.log(1.7))),
            "laser": math.exp(u(math.log(0.6), math.log(2.2))),
            "fwhm_px": u(1.0, 6.0),
            "bloom": u(0.2, 1.0),
            "bloom_px": u(1.5, 4.0),
            "speckle": u(0.0, 0.3),
            "ghost_gain": u(0.2, 0.6),
            "ghost_shift": int(rng.choice([-1, 1]) * rng.integers(8, 40)),
            "ghost_c0": int(rng.integers(0, 400)),
            "ghost_w": int(rng.integers(60, 250)),
            "motion_px": u(1.0, 2.0),
            "motion_angle": u(0.0, math.pi),
            "lens_blur": u(0.5, 1.1),
            "light_dir": (-1.0, u(-0.7, 0.7), u(0.1, 0.9)),
            "ambient": u(0.2, 0.5),
            "gradient": (u(-0.4, 0.4), u(-0.3, 0.3)),
            "vignette": u(0.0, 0.4),
            "noise": u(1.0, 6.0),
            "shot": u(0.0, 0.3),
            "scale": (1.0 + u(-0.01, 0.01), 1.0 + u(-0.01, 0.01)),
            "shift": (u(-2.5, 2.5), u(-2.2, 2.2)),
            "tilt": math.radians(u(-0.3, 0.3)),
            "roll": math.radians(u(-0.3, 0.3)),
            "base_noise": u(1.0, 3.0),
        }
        nominal = RenderOptions()
        opts: dict[str, Any] = {"noise_sigma": draws["base_noise"]}
        if "exposure" in on:
            opts["exposure"] = nominal.exposure * draws["exposure"]
        laser_scale = draws["exposure"] if "exposure" in on else 1.0
        if "stripe" in on:
            laser_scale *= draws["laser"]
            opts["sheet_sigma_m"] = draws["fwhm_px"] * PIXEL_AT_SPINE_M / 2.355
            opts["bloom_gain"] = draws["bloom"]
            opts["bloom_sigma_px"] = draws["bloom_px"]
            opts["speckle"] = draws["speckle"]
        opts["laser_gain"] = nominal.laser_gain * laser_scale
        if "ghosts" in on:
            c0 = draws["ghost_c0"]
            opts["ghost_gain"] = draws["ghost_gain"]
            opts["ghost_shift_px"] = draws["ghost_shift"]
            opts["ghost_cols"] = (c0, c0 + draws["ghost_w"])
        if "blur" in on:
            opts["motion_blur_px"] = draws["motion_px"]
            opts["motion_angle_rad"] = draws["motion_angle"]
            opts["blur_sigma_px"] = draws["lens_blur"]
        if "lighting" in on:
            opts["light_dir"] = draws["light_dir"]
            opts["ambient"] = draws["ambient"]
            opts["light_gradient"] = draws["gradient"]
            opts["vignette"] = draws["vignette"]
        if "noise" in on:
            opts["noise_sigma"] = draws["noise"]
            opts["shot_noise"] = draws["shot"]
        calib = "calibration" in on
        return cls(
            options=RenderOptions(**opts),
            camera_scale=draws["scale"] if calib else (1.0, 1.0),
            principal_shift_px=draws["shift"] if calib else (0.0, 0.0),
            laser_tilt_error_rad=draws["tilt"] if calib else 0.0,
            laser_roll_error_rad=draws["roll"] if calib else 0.0,
            factors=on,
        )

    def true_sensor(self, sensor: SensorModel) -> SensorModel:
        """The sensor as it really is when the nominal one is ``sensor`` (the same object
        when there is no calibration error).

        Made once per variation and nominal sensor: a sensor caches its per-pixel rays and
        undistortion maps, whose lens undistortion of every pixel costs about 0.1 s, so a
        sensor made anew for every frame would pay that every frame."""
        made = self.__dict__.get("_true_sensor")
        if made is not None and made[0] is sensor:
            true: SensorModel = made[1]
            return true
        true = self._make_true_sensor(sensor)
        # a frozen dataclass: the memo goes in the instance's dict, outside its fields
        # (equality, hashing and repr are unchanged)
        self.__dict__["_true_sensor"] = (sensor, true)
        return true

    def _make_true_sensor(self, sensor: SensorModel) -> SensorModel:
        if (
            self.camera_scale == (1.0, 1.0)
            and self.principal_shift_px == (0.0, 0.0)
            and self.laser_tilt_error_rad == 0.0
            and self.laser_roll_error_rad == 0.0
        ):
            return sensor
        K = np.array(sensor.camera_matrix, dtype=np.float64)
        K[0, 0] *= self.camera_scale[0]
        K[1, 1] *= self.camera_scale[1]
        K[0, 2] += self.principal_shift_px[0]
        K[1, 2] += self.principal_shift_px[1]
        p0 = sensor.projector_origin
        n = np.asarray(sensor.laser_normal, np.float64)
        n = _rotation(np.array([0.0, 1.0, 0.0]), -self.laser_tilt_error_rad) @ n
        forward = np.cross(np.array([0.0, 1.0, 0.0]), n)
        n = _rotation(forward, self.laser_roll_error_rad) @ n
        return SensorModel(
            sensor.image_size,
            K,
            sensor.dist_coeffs,
            n,
            float(n @ p0),
            sensor.threshold,
            sensor.baseline_m,
            None,
            f"{sensor.source} (with calibration error)",
        )

    def render(
        self,
        scene: ShelfScene,
        T_shelf_camera: Any,
        sensor: SensorModel,
        rng: np.random.Generator,
    ) -> tuple[NDArray[np.uint8], NDArray[np.uint8]]:
        """The laser-on and laser-off frames of ``scene`` taken with this variation by the
        sensor whose nominal calibration is ``sensor``."""
        options = self.exposed(scene)
        return render_pair(scene, T_shelf_camera, self.true_sensor(sensor), rng, options)

    def exposed(self, scene: ShelfScene) -> RenderOptions:
        """The options with the exposure capped as an auto-exposure would: the brightest
        cover of the scene, facing the light, stays at or below ``MAX_COVER_LEVEL``; the
        laser's gain scales with it."""
        if not scene.books:
            return self.options
        brightest = max(book.albedo for book in scene.books)
        cap = MAX_COVER_LEVEL / max(brightest, 1e-3)
        if self.options.exposure <= cap:
            return self.options
        scale = cap / self.options.exposure
        return dataclasses.replace(
            self.options, exposure=cap, laser_gain=self.options.laser_gain * scale
        )

    def ground_truth(
        self, scene: ShelfScene, T_shelf_camera: Any, sensor: SensorModel
    ) -> list[BookTruth]:
        """The true pose-features of the view (with the true sensor's laser plane)."""
        return ground_truth(scene, T_shelf_camera, self.true_sensor(sensor))
