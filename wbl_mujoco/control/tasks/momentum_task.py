r"""Centroidal angular momentum task: damp the angular momentum about the CoM.

.. math:: A_g^{ang}\dot\nu + \dot A_g^{ang}\nu = \dot L_{ref} + K_d (L_{ref} - L)

with L = :math:`A_g^{ang}\nu` [kg m²/s] (world axes, about the CoM). There is no position-level
error (angular momentum is not integrable), so K_p is unused and the error is zero.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks.task import Task, _vec3


class AngularMomentumTask(Task):
    """Angular momentum damping (3 rows) toward ``L_ref`` (default 0)."""

    def __init__(
        self, weight: npt.ArrayLike = 0.1, kd: npt.ArrayLike = 10.0, name: str = "angular_momentum"
    ) -> None:
        super().__init__(name, 3, weight, 0.0, kd)
        self._ref = np.zeros(3)
        self._rate = np.zeros(3)

    def set_target(
        self, momentum: npt.ArrayLike = (0.0, 0.0, 0.0), rate: npt.ArrayLike = (0.0, 0.0, 0.0)
    ) -> None:
        """Reference angular momentum [kg m²/s] and its rate [N m]."""
        self._ref = _vec3(momentum, "angular momentum")
        self._rate = _vec3(rate, "angular momentum rate")

    def compute_error(self, kin: RobotKinematics) -> np.ndarray:
        return np.zeros(3)

    def compute_jacobian(self, kin: RobotKinematics) -> np.ndarray:
        return kin.centroidal_matrix()[3:6]

    def compute_drift(self, kin: RobotKinematics) -> np.ndarray:
        return kin.centroidal_drift()[3:6]

    def compute_velocity_error(self, kin: RobotKinematics) -> np.ndarray:
        return self._ref - kin.centroidal_momentum()[3:6]

    def reference_acceleration(self) -> np.ndarray:
        return self._rate
