"""The clipped stripe's centres (:func:`bookbot_bt.perception.saturated.saturated_centres`)
as one kernel: per column, the run of saturated rows around the seed rows and its ends
refined by their unsaturated neighbours. The rule and its constants are described in
:mod:`bookbot_bt.perception.saturated`; this is its numpy form's arithmetic, per column."""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _leading(laser: Any, full_scale: int, s: int, c: int, step: int, reach: int) -> int:
    """How many of the rows s, s + step, ... (reach + 1 of them, clamped to the image)
    are saturated before the first that is not."""
    height = laser.shape[0]
    for j in range(reach + 1):
        r = min(max(s + step * j, 0), height - 1)
        if laser[r, c] < full_scale:
            return j
    return reach + 1


@njit(cache=True, nogil=True)
def saturated_kernel(
    laser: Any,
    rows: Any,
    cols: Any,
    shifts: Any,
    full_scale: int,
    sat_run: int,
    sat_reach: int,
) -> Any:
    """Per column of ``cols`` (int64), the middle of the run of saturated rows (``laser``
    uint8 >= ``full_scale``) that holds the row ``rows`` (float64) rounded, or a row
    ``shifts`` away in turn; NaN where no run reaches ``sat_run`` rows."""
    height = laser.shape[0]
    n = cols.shape[0]
    out = np.full(n, np.nan)
    for i in range(n):
        c = cols[i]
        r = rows[i]
        # numpy's cast of a NaN or of a row out of range is the lowest integer: row 0
        start = np.intp(np.rint(r)) if abs(r) < 2.0**62 else np.intp(0)
        start = min(max(start, 0), height - 1)
        for shift in shifts:
            s = min(max(start + shift, 0), height - 1)
            if laser[s, c] < full_scale:
                continue
            up = _leading(laser, full_scale, s, c, -1, sat_reach) - 1
            down = _leading(laser, full_scale, s, c, 1, sat_reach) - 1
            first, last = s - up, s + down
            run = last - first + 1
            above = np.float64(laser[min(max(first - 1, 0), height - 1), c])
            below = np.float64(laser[min(max(last + 1, 0), height - 1), c])
            floor = min(above, below)
            span = max(full_scale - floor, 1.0)
            top = first - min(max((above - floor) / span, 0.0), 1.0)
            bottom = last + min(max((below - floor) / span, 0.0), 1.0)
            if run >= sat_run:
                out[i] = 0.5 * (top + bottom)
                break
    return out
