"""The simulated hand camera and laser projector.

A capture renders the board the camera looks at, from the camera's true pose (forward
kinematics of the arm, wavering included), through the perception package's renderer
(`bookbot_bt.perception.render`): rounded spine edges, titles, the laser sheet from the
projector with its shadows, the sensor file's lens distortion and noise. The frame shows
the stripe when the projector is on. With ``render_variation`` each board gets the
perception renderer's randomised frame factors and each book a randomised look, drawn
once from the seed; with ``latency_s`` a frame shows (and is stamped with) the camera's
pose that long before the capture.
"""

from __future__ import annotations

import dataclasses
import zlib
from typing import TYPE_CHECKING, Any

import numpy as np

from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import Camera, Frame, LaserProjector
from bookbot_bt.drivers.sim.books import Place, SimBook
from bookbot_bt.drivers.sim.geometry import FloatArray, invert

if TYPE_CHECKING:
    from bookbot_bt.drivers.sim.world import SimWorld

#: How far along the optical axis the camera's view is taken to be (SENSOR.md: 0.25 m).
VIEW_DISTANCE_M = 0.25


class SimLaser(LaserProjector):
    """The laser projector: a switch the camera reads."""

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        self._on = False
        self.switches = 0

    def set(self, on: bool) -> None:
        if bool(on) != self._on:
            self.switches += 1
        self._on = bool(on)

    def is_on(self) -> bool:
        return self._on


class SimCamera(Camera):
    """The hand camera: renders what it looks at when asked for a frame."""

    def __init__(self, world: SimWorld, rng: np.random.Generator) -> None:
        self.world = world
        self.rng = rng
        self._boxes: dict[str, tuple[bytes, Any]] = {}
        self._variations: dict[tuple[str, int], Any] = {}
        self.captures = 0

    def capture(self) -> Frame:
        world = self.world
        if world.sensor is None:
            raise DriverError("the simulation has no sensor description", device=self.name)
        stamp_s, T_world_camera = world.camera_pose_at(world.now_s - world.settings.latency_s)
        laser, plain = self.render_pair(T_world_camera)
        self.captures += 1
        world.mark("capture")
        on = world.laser.is_on()
        image = laser if on else plain
        image.setflags(write=False)
        return Frame(image=image, stamp_s=stamp_s, laser_on=on)

    def variation(self, shelf_id: str, board: int) -> Any:
        """The randomised look of a board's frames (``render_variation``), drawn once per
        board from the seed: exposure, stripe, ghosts, blur, lighting, noise and the
        sensor's calibration error (`bookbot_bt.perception.render.RenderVariation`)."""
        from bookbot_bt.perception.render import FRAME_FACTORS, RenderVariation

        key = (shelf_id, board)
        if key not in self._variations:
            crc = zlib.crc32(f"{shelf_id}/{board}".encode())
            rng = np.random.default_rng([self.world.settings.seed, crc, 11])
            self._variations[key] = RenderVariation.sample(rng, factors=FRAME_FACTORS)
        return self._variations[key]

    def view(self, T_world_camera: FloatArray) -> tuple[Any, int] | None:
        """The shelf and board in front of a camera pose (None: nothing in view)."""
        ahead = T_world_camera[:3, 3] + VIEW_DISTANCE_M * T_world_camera[:3, 0]
        return self.world.workplace(ahead)

    def scene(self, shelf: Any, board: int) -> Any:
        """The renderer's scene of one board as the world has it now."""
        from bookbot_bt.perception.render import ShelfScene

        books = tuple(
            self._box(book)
            for book in self.world.board_books(shelf.id, board)
            if book.place is not Place.FLOOR and book.T_shelf_book[0, 3] > -0.4
        )
        b = shelf.board(board)
        return ShelfScene(
            books=books,
            shelf_length_m=shelf.length_m,
            back_depth_m=shelf.depth_m,
            board_above_m=b.clearance_m,
            board_thickness_m=self.world.library.board_thickness_m,
        )

    def render_pair(self, T_world_camera: FloatArray) -> tuple[Any, Any]:
        """Laser-on and laser-off frames from a camera pose in the world."""
        from bookbot_bt.perception.render import RenderOptions, render_pair

        sensor = self.world.sensor
        where = self.view(T_world_camera)
        if where is None:
            width, height = sensor.image_size
            noise = self.rng.normal(8.0, self.world.settings.image_noise, (height, width))
            dark = np.clip(noise, 0, 255).astype(np.uint8)
            return dark, dark.copy()
        shelf, board = where
        T_shelf_camera = invert(shelf.T_world_shelf(board)) @ T_world_camera
        scene = self.scene(shelf, board)
        sigma = self.world.settings.image_noise
        if self.world.settings.render_variation:
            variation = self.variation(shelf.id, board)
            options = variation.exposed(scene)
            options = dataclasses.replace(options, noise_sigma=max(options.noise_sigma, sigma))
            return render_pair(
                scene, T_shelf_camera, variation.true_sensor(sensor), self.rng, options
            )
        options = RenderOptions(noise_sigma=sigma)
        laser, plain = render_pair(scene, T_shelf_camera, sensor, self.rng, options)
        return laser, plain

    def _box(self, book: SimBook) -> Any:
        from bookbot_bt.perception.render import BookBox

        key = book.T_shelf_book.tobytes()
        cached = self._boxes.get(book.id)
        if cached is not None and cached[0] == key:
            return cached[1]
        if cached is not None:
            box = cached[1].moved(book.T_shelf_book)
        else:
            box = BookBox(
                book.T_shelf_book,
                book.thickness_m,
                book.height_m,
                book.depth_m,
                edge_radius_m=book.edge_radius_m,
                albedo=book.albedo,
                title_seed=book.title_seed,
                title=book.title or None,
            )
        if cached is None and self.world.settings.render_variation:
            from bookbot_bt.perception.render import BookLook

            rng = np.random.default_rng([self.world.settings.seed, zlib.crc32(book.id.encode())])
            box = BookLook.sample(rng, ("appearance",)).apply(box)
        self._boxes[book.id] = (key, box)
        return box
