"""The centre of a clipped stripe: the middle of its run of saturated rows.

Where the laser drives the sensor past full scale (a white cover, a strong laser,
blooming that spills charge along the column), the laser frame is flat at 255 over many
rows; the difference from the laser-off frame there is only the cover's noise, and no
estimator on it finds the centre. The profile across the sheet is symmetric (the laser's
own profile, the blur and the bloom all are), so its centre is the middle of the run of
saturated rows, with each end refined by how far its first unsaturated neighbour
reaches toward full scale (linear interpolation of the level crossing).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: A pixel at or above this level is saturated.
FULL_SCALE = 254
#: Runs of at least SAT_RUN saturated rows take their middle as the centre (narrower
#: clipped tops are handled by the centre of gravity).
SAT_RUN = 4
#: Rows searched above and below the estimate for the run's ends.
SAT_REACH = 20


#: Seeds tried in turn, from the estimated row: the first whose run is long enough wins.
SHIFTS = (0, -1, 1, -2, 2)
_SHIFTS = np.array(SHIFTS, np.int64)


def saturated_centres(
    laser: NDArray[np.uint8], rows: FloatArray, cols: NDArray[np.intp]
) -> FloatArray:
    """Per column, the middle of the run of saturated rows that holds the estimated
    stripe row ``rows`` (or a row next to it: SHIFTS in turn); NaN where there is no run
    of SAT_RUN. One compiled pass over the columns
    (:mod:`bookbot_bt.perception.kernels.saturated`)."""
    from bookbot_bt.perception.kernels.saturated import saturated_kernel

    out: FloatArray = saturated_kernel(
        np.ascontiguousarray(laser, np.uint8),
        np.ascontiguousarray(rows, np.float64),
        np.ascontiguousarray(cols, np.int64),
        _SHIFTS,
        FULL_SCALE,
        SAT_RUN,
        SAT_REACH,
    )
    return out
