r"""Toe-down early swing: a climbing swing foot at its ankle's dorsiflexion limit may pitch.

The swing-foot task holds the sole level (its reference orientation, world frame). A foot
that lifts off far behind the CoM rises by bending its knee: the shank leans forward over the
foot, and a level sole then needs more dorsiflexion. At this robot's walking height the ankle
starts near its limit already (−1.02 of −1.2 rad at the lift-off of ``random_50`` draw 10's
step 1, the rear foot 0.46 m behind the CoM after a huge rise). At the limit a level sole and
a rising foot exclude each other, and the QP traded the height: the sole stayed at 0.117 m
while its reference rose to 0.21 m, its toe struck the riser of the 0.13 m step it was to
cross (415 N on the foot body) and the robot fell in that step. People point the toe down
in early swing. So does the controller: while a swing foot that its caller allows (the first
part of a climbing swing, :meth:`~wbl_mujoco.control.driver.ScenarioDriver._toe_down_feet`)
has its ankle pitch q within ``margin`` of the lower limit :math:`q_{min}`,

.. math:: q < q_{min} + \text{margin},

the pitch row of its task weighs ``share`` of its other rows (the row about the world y
axis: the walks run along +x, so that is the sole's pitch). The foot then pitches toe-down
with the shank instead of holding its height back; away from the limit the row weighs as
the others, so the foot stays level where it can.
"""

from __future__ import annotations

from dataclasses import dataclass

from wbl_mujoco.exceptions import WblError

PITCH_ROW = 4
"""Index of the pitch row (angular, about world y) in a six-row frame task (x, y, z, rx, ry,
rz)."""


@dataclass(frozen=True)
class SwingPitchRule:
    """The toe-down test and the pitch row's share (module docstring).

    Attributes:
        margin: [rad] from the ankle-pitch lower limit (dorsiflexion); <= 0 turns it off.
        share: the pitch row's weight as a fraction of the task's weight, in [0, 1].
    """

    margin: float = 0.1
    share: float = 0.1

    def __post_init__(self) -> None:
        if not 0.0 <= self.share <= 1.0:
            raise WblError(f"SwingPitchRule: share must lie in [0, 1], got {self.share}")

    @property
    def enabled(self) -> bool:
        return self.margin > 0.0

    def pitch_scale(self, ankle_pitch: float, lower_limit: float) -> float:
        """Factor on the pitch row's weight: ``share`` within ``margin`` [rad] of the limit
        (both in [rad]), 1 elsewhere."""
        if self.enabled and ankle_pitch < lower_limit + self.margin:
            return self.share
        return 1.0
