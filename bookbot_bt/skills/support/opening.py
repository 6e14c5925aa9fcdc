"""How wide the fingers open for a book: its thickness plus a margin, within the gripper.

The margin is the clearance the two fingers leave beside the book before they swing down
(half on each side). A finger that lands more than the sim's and the paper's 2 mm on a
book's top edge tips it, and a tipped book slips out of the grasp once it leaves the board;
the wavering hand misses by up to 5 mm, so the fingers open wide, as far as the gripper
allows. A recovery after a finger landed on a spine widens it further (``WIDEN_KEY``).
"""

from __future__ import annotations

#: Blackboard key of the extra opening a recovery asks the next attempt for (m).
WIDEN_KEY = "/fetch/widen_m"

#: Left free below the gripper's widest opening (m).
SPARE_M = 0.0005


def opening_margin_m(thickness_m: float, margin_m: float, max_width_m: float) -> float:
    """The margin that can be used: ``margin_m``, less what would exceed ``max_width_m``.

    Never negative: a book thicker than the gripper opens is refused by whoever plans.
    """
    return max(0.0, min(margin_m, max_width_m - SPARE_M - thickness_m))
