r"""Heel-off: when a trailing stance foot rests on its toe edge instead of its whole sole.

A flat stance foot left behind by the CoM bends its ankle: the leg leans forward over a foot
that stays level. At this robot's walking height the ankle pitch sits near its dorsiflexion
limit already (about −1.05 of −1.2 rad standing); the end of a huge drop's step, the CoM
0.35 m ahead of and 0.65 m above the upper stance foot, needs more than the limit, and the
flat foot then holds the CoM back and up (measured: 3 cm behind and 3–5 cm above the plan at
the switch, ankle at −1.19). People lift the heel there. So does the controller: a stance foot
whose ankle pitch q comes within ``margin`` of its lower limit :math:`q_{min}` while the CoM
lies more than ``lead`` ahead of its sole centre along the sole's x axis,

.. math:: q < q_{min} + \text{margin} \quad\text{and}\quad (c - p_{sole}) \cdot e_x > \text{lead},

goes on its toe edge (:class:`~wbl_mujoco.control.contact.ToeContact` in the QP, the toe
site's pose with its pitch weakly held level in the reference IK) and stays there until it
leaves the support (its lift-off); it lands flat again. A foot that carries the CoM (ahead of
it or over it) never lifts its heel. The controller applies the rule
(:meth:`~wbl_mujoco.control.controller.WholeBodyController.allow_heel_off`) only to a foot that
is the only one down, on a step down that its caller allows:

- in a stop's double support both feet carry the CoM (a rear foot on its toes there put an arm
  on the rail in the final stop of ``stairs_moderate``);
- on the level a heel-off 27 ms before the other foot's touchdown cost 7 QP fallbacks in
  ``human_flat`` (:data:`~wbl_mujoco.control.walk_tuning.HEEL_OFF_DROP`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbl_mujoco.exceptions import WblError


@dataclass(frozen=True)
class HeelOffRule:
    """The heel-off test (module docstring).

    Attributes:
        margin: [rad] from the ankle-pitch lower limit (dorsiflexion); <= 0 turns heel-off off.
        lead: [m] the CoM ahead of the sole centre, along the sole's x axis (world frame).
    """

    margin: float = 0.05
    lead: float = 0.10

    def __post_init__(self) -> None:
        if self.lead < 0.0:
            raise WblError(f"HeelOffRule: lead must be >= 0, got {self.lead}")

    @property
    def enabled(self) -> bool:
        return self.margin > 0.0

    def lifts(self, ankle_pitch: float, lower_limit: float, sole_position: np.ndarray,
              sole_rotation: np.ndarray, com: np.ndarray) -> bool:
        """Whether a flat stance foot lifts its heel now.

        Args:
            ankle_pitch: measured ankle pitch [rad]; lower_limit: its lower bound [rad].
            sole_position: (3,) sole centre [m]; sole_rotation: (3, 3) sole to world.
            com: (3,) measured CoM [m] (world frame).
        """
        if not self.enabled or ankle_pitch >= lower_limit + self.margin:
            return False
        ahead = float((com - sole_position) @ sole_rotation[:, 0])
        return ahead > self.lead
