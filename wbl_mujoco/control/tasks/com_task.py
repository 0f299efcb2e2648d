r"""Centre-of-mass task: :math:`J_{com}\dot\nu + \dot J_{com}\nu = \ddot c_{ref} +
\mathrm{sat}_L\big(K_p(c_{ref}-c) + K_d(\dot c_{ref}-\dot c)\big)` [m/s²], world frame, with
the PD feedback saturated per axis at L (:meth:`ComTask.set_feedback_limit`; none by
default)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks.task import TargetNotSet, Task, _vec3
from wbl_mujoco.exceptions import WblError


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
        self._limit = np.full(3, np.inf)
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

    def set_feedback_limit(self, limit: npt.ArrayLike) -> None:
        """Saturate the PD feedback at ``limit`` [m/s²] per world axis (inf: none). The
        reference acceleration is not saturated."""
        lim = np.broadcast_to(np.asarray(limit, dtype=np.float64), (3,)).copy()
        if np.any(np.isnan(lim)) or np.any(lim <= 0.0):
            raise WblError("CoM feedback limit must be > 0 (inf: none) per axis")
        self._limit = lim

    def feedback(self, kin: RobotKinematics) -> np.ndarray:
        """The PD feedback, saturated at the feedback limit (k,)."""
        return np.clip(super().feedback(kin), -self._limit, self._limit)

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
