"""The gripper's finger plates, as the simulation and the planner see them."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FingerGeometry:
    """Two flat finger plates sliding symmetrically along the gripper's z axis.

    In the ``gripper`` frame the fingers point along +x and slide along z; the left finger
    sits at +z. Each plate is a box ``length_m`` (x) by ``width_m`` (y) by ``thickness_m``
    (z) whose inner face lies at z = +-opening/2 and whose near end is ``base_offset_m``
    in front of the swing axis (the gripper frame's origin). ``finger_*_tip`` frames sit
    at the centre of each plate's far edge on its inner face.

    Attributes:
        thickness_m: plate thickness (along the sliding axis).
        length_m: plate length (along the fingers).
        width_m: plate width (across the fingers, in the plate's plane).
        base_offset_m: distance from the swing axis to the plates' near end.
        max_opening_m: widest opening between the inner faces.
    """

    thickness_m: float
    length_m: float
    width_m: float
    base_offset_m: float
    max_opening_m: float

    @property
    def reach_m(self) -> float:
        """Distance from the swing axis to the fingertips."""
        return self.base_offset_m + self.length_m
