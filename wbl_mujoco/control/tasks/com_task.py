r"""Centre-of-mass task: :math:`J_{com}\dot\nu + \dot J_{com}\nu = \ddot c_{ref} + K_p(c_{ref}-c)
+ K_d(\dot c_{ref}-\dot c)` [m/s²], world frame."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks.task import TargetNotSet, Task, _vec3


class ComTask(Task):
    """CoM position task (3 rows, world x, y, z)."""

    def __init__(
        self,
        weight: npt.ArrayLike = 1.0,
        kp: npt.ArrayLike = 100.0,
        kd: npt.ArrayLike = 20.0,
        name: str = "com",
    ) -> None:
        super().__init__(name, 3, weight, kp, kd)
        self._pos: np.ndarray | None = None
        self._vel = np.zeros(3)
        self._acc = np.zeros(3)

    def set_target(
        self,
        position: npt.ArrayLike,
        velocity: npt.ArrayLike = (0.0, 0.0, 0.0),
        acceleration: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> None:
        """CoM reference: position [m], velocity [m/s], acceleration [m/s²] (copies)."""
        self._pos = _vec3(position, "CoM position")
        self._vel = _vec3(velocity, "CoM velocity")
        self._acc = _vec3(acceleration, "CoM acceleration")

    @property
    def target(self) -> np.ndarray:
        if self._pos is None:
            raise TargetNotSet(self.name)
        return self._pos

    def compute_error(self, kin: RobotKinematics) -> np.ndarray:
        return self.target - kin.com

    def compute_jacobian(self, kin: RobotKinematics) -> np.ndarray:
        return kin.com_jacobian()

    def compute_drift(self, kin: RobotKinematics) -> np.ndarray:
        return kin.com_drift()

    def compute_velocity_error(self, kin: RobotKinematics) -> np.ndarray:
        return self._vel - kin.com_velocity()

    def reference_acceleration(self) -> np.ndarray:
        return self._acc
