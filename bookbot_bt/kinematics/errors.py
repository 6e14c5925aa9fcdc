"""The kinematics package's errors: no IK solution, and a plan that cannot be made."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from bookbot_bt.errors import BookbotError

#: Why an IK failed: the target is too far, a joint limit stops it, or it did not converge.
IK_REASONS = ("out_of_reach", "joint_limit", "no_convergence")


class NoIKSolution(BookbotError):
    """No joint configuration puts the frame on the target.

    Attributes:
        reason: one of ``IK_REASONS``.
        best_error: the smallest error reached, ``|position error| + |rotation error|``
            (m + rad); ``best_error_m`` and ``best_error_rad`` give the two parts.
        frame: the frame that was solved for.
        joint: for ``joint_limit``, the joint that sat at its limit ("" otherwise).
        q_best: the configuration of the smallest error (read-only), None if not known.
    """

    def __init__(
        self,
        reason: str,
        best_error: float,
        *,
        frame: str = "",
        joint: str = "",
        detail: str = "",
        best_error_m: float = float("nan"),
        best_error_rad: float = float("nan"),
        q_best: npt.NDArray[np.float64] | None = None,
    ) -> None:
        if reason not in IK_REASONS:
            raise ValueError(f"unknown IK failure reason {reason!r}")
        self.reason = reason
        self.best_error = float(best_error)
        self.frame = frame
        self.joint = joint
        self.detail = detail
        self.best_error_m = float(best_error_m)
        self.best_error_rad = float(best_error_rad)
        self.q_best = q_best
        where = f" for frame {frame!r}" if frame else ""
        text = f"no IK solution{where}: {reason.replace('_', ' ')}"
        if detail:
            text += f" ({detail})"
        text += f"; best error {self.best_error:.3g}"
        super().__init__(text)


class PlanningError(BookbotError):
    """A motion cannot be planned; the message says which phase and why."""

    def __init__(self, message: str, *, phase: str = "") -> None:
        self.phase = phase
        super().__init__(f"{phase}: {message}" if phase else message)


class CollisionError(PlanningError):
    """A planned motion would hit something: the robot link and the obstacle are named."""

    def __init__(self, link: str, obstacle: str, *, phase: str = "", time_s: float = 0.0) -> None:
        self.link = link
        self.obstacle = obstacle
        self.time_s = float(time_s)
        super().__init__(
            f"link {link!r} would hit {obstacle!r} at t = {self.time_s:.2f} s", phase=phase
        )
