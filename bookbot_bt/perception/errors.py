"""The perception package's error: bad frames, bad sensor files, failed calibrations."""

from __future__ import annotations

from bookbot_bt.errors import BookbotError


class PerceptionError(BookbotError):
    """Perception cannot use its input; the message says which input and why.

    Attributes:
        source: the file or input the problem is in ("laser_image", "sensor.yaml").
        key: the key inside that file, if any ("camera.dist_coeffs").
    """

    def __init__(self, message: str, *, source: str = "", key: str = "") -> None:
        self.source = source
        self.key = key
        where = ": ".join(part for part in (source, key) if part)
        super().__init__(f"{where}: {message}" if where else message)
