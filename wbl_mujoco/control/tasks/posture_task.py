r"""Joint posture task: :math:`\ddot q_j = \ddot q_{ref} + K_p(q_{ref}-q_j) + K_d(\dot q_{ref}-\dot
q_j)` [rad/s²] on the actuated joints (Pinocchio order, ``v[6:]``); the reference typically comes
from the mink IK layer (:mod:`wbl_mujoco.control.ik`)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks.task import TargetNotSet, Task
from wbl_mujoco.exceptions import WblError


class PostureTask(Task):
    """Posture of the nj actuated joints (the free flyer is not constrained)."""

    def __init__(
        self,
        nv: int,
        weight: npt.ArrayLike = 1e-2,
        kp: npt.ArrayLike = 50.0,
        kd: npt.ArrayLike = 14.0,
        name: str = "posture",
    ) -> None:
        super().__init__(name, nv - 6, weight, kp, kd)
        self._jac = np.zeros((nv - 6, nv))
        self._jac[:, 6:] = np.eye(nv - 6)
        self._q: np.ndarray | None = None
        self._v = np.zeros(nv - 6)
        self._a = np.zeros(nv - 6)

    def _joint_vec(self, value: npt.ArrayLike, what: str) -> np.ndarray:
        arr = np.array(value, dtype=np.float64)
        if arr.shape != (self.dim,):
            raise WblError(f"posture {what} has shape {arr.shape}; expected ({self.dim},)")
        return arr

    def set_target(
        self,
        q_joints: npt.ArrayLike,
        v_joints: npt.ArrayLike | None = None,
        a_joints: npt.ArrayLike | None = None,
    ) -> None:
        """Joint reference [rad], [rad/s], [rad/s²] (JOINT_NAMES order; copies)."""
        self._q = self._joint_vec(q_joints, "position")
        self._v = np.zeros(self.dim) if v_joints is None else self._joint_vec(v_joints, "velocity")
        self._a = (
            np.zeros(self.dim) if a_joints is None else self._joint_vec(a_joints, "acceleration")
        )

    @property
    def target(self) -> np.ndarray:
        if self._q is None:
            raise TargetNotSet(self.name)
        return self._q

    def compute_error(self, kin: RobotKinematics) -> np.ndarray:
        return self.target - kin.q[7:]

    def compute_jacobian(self, kin: RobotKinematics) -> np.ndarray:
        return self._jac

    def compute_drift(self, kin: RobotKinematics) -> np.ndarray:
        return np.zeros(self.dim)

    def compute_velocity_error(self, kin: RobotKinematics) -> np.ndarray:
        return self._v - kin.v[6:]

    def reference_acceleration(self) -> np.ndarray:
        return self._a
