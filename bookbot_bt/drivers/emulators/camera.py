"""An emulated hand camera (``emulator://camera``): a test pattern of books on a shelf.

Grey books (about 100) with dark gaps between them and, while the attached laser is on, a
bright stripe (above 200) across them, as the paper's sensor sees it. Deterministic: the
same pattern every frame, stamped with the clock's time.
"""

from __future__ import annotations

import numpy as np

from bookbot_bt.clock import Clock, WallClock
from bookbot_bt.drivers.interfaces import Camera, Frame, LaserProjector


class PatternCamera(Camera):
    """A `Camera` that renders a fixed shelf pattern."""

    def __init__(self, *, clock: Clock | None = None, width: int = 512, height: int = 440) -> None:
        self.clock: Clock = clock if clock is not None else WallClock()
        self.laser: LaserProjector | None = None
        image = np.full((height, width), 100, dtype=np.uint8)
        for column in range(0, width, 48):
            image[:, column : column + 3] = 30  # the gaps between books
        self._dark = image
        lit = image.copy()
        row = height // 2
        lit[row - 1 : row + 2, :] = 230
        self._lit = lit
        self._dark.setflags(write=False)
        self._lit.setflags(write=False)

    def attach_laser(self, laser: LaserProjector) -> None:
        """Show the stripe while ``laser`` is on."""
        self.laser = laser

    def capture(self) -> Frame:
        on = self.laser.is_on() if self.laser is not None else False
        return Frame(self._lit if on else self._dark, self.clock.now(), on)
