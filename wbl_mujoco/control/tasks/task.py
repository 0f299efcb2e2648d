r"""Base class of the whole-body QP's motion tasks.

A task asks the robot's acceleration :math:`\dot\nu` for a task-space acceleration

.. math:: J(q)\,\dot\nu + \dot J(q,\nu)\,\nu = a^* = a_{ref} + K_p e + K_d (\dot x_{ref} - J\nu),

with e the task error (target minus current), so its QP objective is the weighted least-squares
term :math:`\tfrac12 \| A\dot\nu - b \|^2_W` with :math:`A = J`, :math:`b = a^* - \dot J\nu` and
W = diag(weight). Subclasses implement :meth:`compute_error`, :meth:`compute_jacobian`,
:meth:`compute_drift` and :meth:`compute_velocity`.
"""

from __future__ import annotations

import abc
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.finite import all_finite
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.exceptions import WblError


class TargetNotSet(WblError):
    """A task was evaluated before its target was set."""

    def __init__(self, task: str) -> None:
        super().__init__(f"task {task!r}: target not set (call set_target first)")


class Objective(NamedTuple):
    """Least-squares term ½‖A ν̇ − b‖²_W.

    Attributes:
        a: (k, nv) task matrix.
        b: (k,) desired value of A ν̇.
        weight: (k,) per-row weights [cost]/[(task unit)/s²]².
    """

    a: np.ndarray
    b: np.ndarray
    weight: np.ndarray


def _vec(value: npt.ArrayLike, dim: int, what: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if arr.shape == (1,):
        arr = np.full(dim, float(arr[0]))
    if arr.shape != (dim,):
        raise WblError(f"{what} must have shape (1,) or ({dim},), got {arr.shape}")
    if not (arr.min() >= 0.0 and all_finite(arr)):  # (a nan fails the comparison)
        raise WblError(f"{what} must be finite and >= 0")
    return arr


class Task(abc.ABC):
    """A PD acceleration task (see the module docstring).

    Args:
        name: label.
        dim: task dimension k.
        weight: QP weight, shape (1,) or (k,).
        kp: stiffness [1/s²], shape (1,) or (k,).
        kd: damping [1/s], shape (1,) or (k,).

    Attributes:
        enabled: False when every weight is 0 (the QP then skips the task).
        row_scale: (k,) per-row factor on the weight in the objective (ones; a controller
            rule may lower a row for a tick, e.g.
            :class:`~wbl_mujoco.control.swing_pitch.SwingPitchRule`).
    """

    def __init__(
        self, name: str, dim: int, weight: npt.ArrayLike, kp: npt.ArrayLike, kd: npt.ArrayLike
    ) -> None:
        self.name = name
        self.dim = dim
        self.weight = _vec(weight, dim, f"task {name!r} weight")
        self.enabled = bool(np.any(self.weight))
        self.kp = _vec(kp, dim, f"task {name!r} kp")
        self.kd = _vec(kd, dim, f"task {name!r} kd")
        self.row_scale = np.ones(dim)
        self._weight_eff = np.zeros(dim)  # weight * row_scale, the objective's (reused)

    def set_weight(self, weight: npt.ArrayLike) -> None:
        """Replace the weight (shape (1,) or (k,), >= 0; 0 disables the task)."""
        self.weight = _vec(weight, self.dim, f"task {self.name!r} weight")
        self.enabled = bool(np.any(self.weight))

    def set_gains(self, kp: npt.ArrayLike, kd: npt.ArrayLike) -> None:
        """Replace the PD gains."""
        self.kp = _vec(kp, self.dim, f"task {self.name!r} kp")
        self.kd = _vec(kd, self.dim, f"task {self.name!r} kd")

    @abc.abstractmethod
    def compute_error(self, kin: RobotKinematics) -> np.ndarray:
        """Task error e (k,): target minus current."""

    @abc.abstractmethod
    def compute_jacobian(self, kin: RobotKinematics) -> np.ndarray:
        """Task Jacobian J (k, nv)."""

    @abc.abstractmethod
    def compute_drift(self, kin: RobotKinematics) -> np.ndarray:
        """:math:`\\dot J \\nu` (k,): the task acceleration at zero ν̇."""

    @abc.abstractmethod
    def compute_velocity_error(self, kin: RobotKinematics) -> np.ndarray:
        """Reference task velocity minus current task velocity (k,)."""

    @abc.abstractmethod
    def reference_acceleration(self) -> np.ndarray:
        """Feed-forward task acceleration :math:`a_{ref}` (k,)."""

    def feedback(self, kin: RobotKinematics) -> np.ndarray:
        """The PD feedback :math:`K_p e + K_d \\dot e` (k,)."""
        return self.kp * self.compute_error(kin) + self.kd * self.compute_velocity_error(kin)

    def desired_acceleration(self, kin: RobotKinematics) -> np.ndarray:
        """:math:`a^* = a_{ref} + K_p e + K_d \\dot e` (k,)."""
        return self.reference_acceleration() + self.feedback(kin)

    def compute_qp_objective(self, kin: RobotKinematics) -> Objective:
        """Objective(A = J, b = a* − J̇ν, weight · row_scale)."""
        np.multiply(self.weight, self.row_scale, out=self._weight_eff)
        return Objective(
            self.compute_jacobian(kin),
            self.desired_acceleration(kin) - self.compute_drift(kin),
            self._weight_eff,
        )

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(name={self.name!r}, dim={self.dim}, "
            f"weight={self.weight.max():g}, kp={self.kp.max():g}, kd={self.kd.max():g})"
        )


def _vec3(value: npt.ArrayLike, what: str) -> np.ndarray:
    arr = np.array(value, dtype=np.float64)
    if arr.shape != (3,) or not all_finite(arr):
        raise WblError(f"{what} must be a finite vector of shape (3,), got {arr.shape}")
    return arr
