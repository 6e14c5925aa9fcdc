"""Drawing what perception found on the frame (the paper's figures 7, 8 and 11)."""

from __future__ import annotations

import math
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from bookbot_bt.perception.locate import Perception
from bookbot_bt.perception.sensor import SensorModel

HALF_LINE_ROWS = 90


def draw_overlay(image: NDArray[np.uint8], sensor: SensorModel, result: Perception) -> Any:
    """A colour, rectified copy of ``image`` with the stripe points (green), the spine
    edges at the stripe (red), the fitted spine lines (yellow) and each book's label."""
    rect = sensor.undistort(image)
    out = cv2.cvtColor(rect, cv2.COLOR_GRAY2BGR)
    for col, row in result.pixels:
        if math.isfinite(col) and math.isfinite(row):
            cv2.circle(out, (round(col), round(row)), 0, (0, 200, 0), -1)
    for i, book in enumerate(result.books):
        colour = (0, 160, 255) if book.partial else (0, 255, 255)
        if i < len(result.edge_lines):
            for col0, slope, row0 in result.edge_lines[i]:
                top = (round(col0 - slope * HALF_LINE_ROWS), round(row0 - HALF_LINE_ROWS))
                bottom = (round(col0 + slope * HALF_LINE_ROWS), round(row0 + HALF_LINE_ROWS))
                cv2.line(out, top, bottom, colour, 1, cv2.LINE_AA)
        for col in (book.col_left, book.col_right):
            if math.isfinite(col) and math.isfinite(book.row):
                c, r = round(col), round(book.row)
                cv2.line(out, (c, r - 6), (c, r + 6), (0, 0, 255), 1)
        label = f"{i} {book.thickness * 1e3:.0f}mm {math.degrees(book.lean):+.0f}d"
        anchor = (round(book.col_left) + 1, max(round(book.row) - 12 - 12 * (i % 2), 10))
        cv2.putText(out, label, anchor, cv2.FONT_HERSHEY_SIMPLEX, 0.33, colour, 1, cv2.LINE_AA)
    return out
