"""The simulated hand camera and laser projector.

A capture renders the board the camera looks at, from the camera's true pose (forward
kinematics of the arm, wavering included), through the perception package's renderer
(`bookbot_bt.perception.render`): rounded spine edges, titles, the laser sheet from the
projector with its shadows, the sensor file's lens distortion and noise. The frame shows
the stripe when the projector is on. With ``render_variation`` each board gets the
perception renderer's randomised frame factors and each book a randomised look, drawn
once from the seed; with ``latency_s`` a frame shows (and is stamped with) the camera's
pose that long before the capture.

Frames come asynchronously, as from a real camera: `SimCamera.request` takes a snapshot of
the world on the tick (the camera's pose at the exposure instant, the laser's state, the
poses of the books of the board in view: copies, cheap) and renders it in the camera's
own thread, so the frame shows the world at the capture instant however long the render
takes. Renders run one at a time in request order with the camera's own random stream,
so a run repeats for a seed; a cancelled request's render still runs (it draws the same
noise) and its frame is dropped. The request is due at the exposure instant: under the
simulated clock the runner waits for it before the next tick (`bookbot_bt.lockstep`).
"""

from __future__ import annotations

import dataclasses
import threading
import zlib
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from bookbot_bt.drivers.errors import DriverError
from bookbot_bt.drivers.interfaces import Camera, Frame, FrameRequest, LaserProjector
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


@dataclass(frozen=True, eq=False)
class Snapshot:
    """What a frame shows, taken from the world on the tick (copies: the world moves on).

    ``place`` is the shelf and board in view (None: nothing in view); ``books`` each book
    of that board with its pose in the shelf frame at the exposure instant.
    """

    stamp_s: float
    laser_on: bool
    T_world_camera: FloatArray
    place: tuple[Any, int] | None
    books: tuple[tuple[SimBook, FloatArray], ...]


class SimCamera(Camera):
    """The hand camera: snapshots the world on request and renders in its own thread."""

    def __init__(self, world: SimWorld, rng: np.random.Generator) -> None:
        self.world = world
        self.rng = rng
        self._boxes: dict[str, tuple[bytes, Any]] = {}
        self._variations: dict[tuple[str, int], Any] = {}
        self.captures = 0
        self._renderer: ThreadPoolExecutor | None = None
        self._lock = threading.Lock()
        self._start_renderer()

    def _start_renderer(self) -> ThreadPoolExecutor:
        """The render thread, started now (not on the tick of the first request)."""
        with self._lock:
            if self._renderer is None:
                self._renderer = ThreadPoolExecutor(1, thread_name_prefix="bookbot-sim-camera")
                self._renderer.submit(int).result()
            return self._renderer

    def request(self) -> FrameRequest:
        world = self.world
        if world.sensor is None:
            raise DriverError("the simulation has no sensor description", device=self.name)
        stamp_s, T_world_camera = world.camera_pose_at(world.now_s - world.settings.latency_s)
        shot = self.snapshot(T_world_camera, stamp_s, world.laser.is_on())
        self.captures += 1
        world.mark("capture")
        rendered = self._start_renderer().submit(self._frame, shot)
        delivered: Future[Frame] = Future()

        def deliver(done: Future[Frame]) -> None:
            if not delivered.set_running_or_notify_cancel():
                return  # cancelled: the frame is dropped
            if done.cancelled():  # the camera was closed before it rendered
                delivered.set_exception(DriverError("the camera was closed", device=self.name))
                return
            error = done.exception()
            if error is not None:
                delivered.set_exception(error)
            else:
                delivered.set_result(done.result())

        rendered.add_done_callback(deliver)
        return FrameRequest(delivered, due_s=world.now_s)

    def capture(self) -> Frame:
        return self.request().result(self.capture_timeout_s)

    def close(self) -> None:
        with self._lock:
            renderer, self._renderer = self._renderer, None
        if renderer is not None:
            renderer.shutdown(wait=True, cancel_futures=True)

    def snapshot(
        self, T_world_camera: FloatArray, stamp_s: float = 0.0, laser_on: bool = False
    ) -> Snapshot:
        """The world as a frame from ``T_world_camera`` shows it, now (cheap: copies)."""
        pose = np.array(T_world_camera, dtype=np.float64)
        place = self.view(pose)
        books: tuple[tuple[SimBook, FloatArray], ...] = ()
        if place is not None:
            books = tuple((book, book.T_shelf_book.copy()) for book in self._in_view(*place))
        return Snapshot(float(stamp_s), bool(laser_on), pose, place, books)

    def _frame(self, shot: Snapshot) -> Frame:
        """Render a snapshot (in the camera's thread): the frame of its laser state."""
        laser, plain = self.render_snapshot(shot)
        image = laser if shot.laser_on else plain
        image.setflags(write=False)
        return Frame(image=image, stamp_s=shot.stamp_s, laser_on=shot.laser_on)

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

    def _in_view(self, shelf: Any, board: int) -> list[SimBook]:
        return [
            book
            for book in self.world.board_books(shelf.id, board)
            if book.place is not Place.FLOOR and book.T_shelf_book[0, 3] > -0.4
        ]

    def scene(self, shelf: Any, board: int) -> Any:
        """The renderer's scene of one board as the world has it now."""
        books = tuple((book, book.T_shelf_book.copy()) for book in self._in_view(shelf, board))
        return self._scene(shelf, board, books)

    def _scene(self, shelf: Any, board: int, books: tuple[tuple[SimBook, FloatArray], ...]) -> Any:
        from bookbot_bt.perception.render import ShelfScene

        b = shelf.board(board)
        return ShelfScene(
            books=tuple(self._box(book, T) for book, T in books),
            shelf_length_m=shelf.length_m,
            back_depth_m=shelf.depth_m,
            board_above_m=b.clearance_m,
            board_thickness_m=self.world.library.board_thickness_m,
        )

    def render_pair(self, T_world_camera: FloatArray) -> tuple[Any, Any]:
        """Laser-on and laser-off frames from a camera pose in the world, now (blocking)."""
        return self.render_snapshot(self.snapshot(T_world_camera))

    def render_snapshot(self, shot: Snapshot) -> tuple[Any, Any]:
        """Laser-on and laser-off frames of a snapshot."""
        from bookbot_bt.perception.render import RenderOptions, render_pair

        sensor = self.world.sensor
        if shot.place is None:
            width, height = sensor.image_size
            noise = self.rng.normal(8.0, self.world.settings.image_noise, (height, width))
            dark = np.clip(noise, 0, 255).astype(np.uint8)
            return dark, dark.copy()
        shelf, board = shot.place
        T_shelf_camera = invert(shelf.T_world_shelf(board)) @ shot.T_world_camera
        scene = self._scene(shelf, board, shot.books)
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

    def _box(self, book: SimBook, T_shelf_book: FloatArray) -> Any:
        from bookbot_bt.perception.render import BookBox

        key = T_shelf_book.tobytes()
        cached = self._boxes.get(book.id)
        if cached is not None and cached[0] == key:
            return cached[1]
        if cached is not None:
            box = cached[1].moved(T_shelf_book)
        else:
            box = BookBox(
                T_shelf_book,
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
