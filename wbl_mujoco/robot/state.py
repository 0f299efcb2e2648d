r"""The one mapping between the humanoid's MuJoCo state and its Pinocchio state.

Conventions (robot-local vectors: the robot's qpos block of length 29 and its dof block of
length 28, see :class:`~wbl_mujoco.robot.robot_index.RobotIndex`):

=============  =============================================  ==================================
               MuJoCo (free joint + hinges)                   Pinocchio (free flyer + revolute)
=============  =============================================  ==================================
position       (p, q_w, q_x, q_y, q_z, joints in MJ order)    (p, q_x, q_y, q_z, q_w, JOINT_NAMES)
velocity       (ṗ in world, ω in pelvis frame, joints)        (Rᵀṗ, ω, joints) both in pelvis frame
=============  =============================================  ==================================

with p the pelvis origin in the world [m], R the pelvis orientation (pelvis to world) and ω the
pelvis angular velocity expressed in the pelvis frame [rad/s]. Joint entries are matched by
*name* (explicit index permutation), never by assuming the two orders agree.

The velocity map is linear, ν_pin = T(q) ν_mj with

.. math::

    T(q) = \begin{bmatrix} R^\top & 0 & 0 \\ 0 & I_3 & 0 \\ 0 & 0 & P \end{bmatrix},

P the joint permutation. T is orthogonal (Tᵀ = T⁻¹), so by power duality
(τ_mjᵀ ν_mj = τ_pinᵀ ν_pin) generalised forces map as τ_mj = Tᵀ τ_pin, τ_pin = T τ_mj, the
mass matrix as M_mj = Tᵀ M_pin T, and Jacobians as J_mj = J_pin T. Accelerations pick up the
derivative of T: Pinocchio's free-flyer acceleration is d/dt(Rᵀṗ) = Rᵀp̈ − ω × (Rᵀṗ), so

.. math::

    \dot\nu_{pin} = T \dot\nu_{mj} + \delta, \quad
    \delta = (-\omega \times v_{lin},\ 0,\ 0), \quad v_{lin} = R^\top \dot p,

and therefore MuJoCo's bias force is ``qfrc_bias = Tᵀ (h_pin + M_pin δ)`` with h_pin
Pinocchio's ``nonLinearEffects``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import NQ, NV
from wbl_mujoco.robot.robot_index import RobotIndex


def quat_wxyz_to_matrix(quat: npt.ArrayLike) -> np.ndarray:
    """Rotation matrix (3, 3) of a quaternion (w, x, y, z); the quaternion is normalised first."""
    w, x, y, z = np.asarray(quat, dtype=np.float64) / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _check(vec: npt.ArrayLike, size: int, what: str) -> np.ndarray:
    arr = np.asarray(vec, dtype=np.float64)
    if arr.shape != (size,):
        raise WblError(f"{what} has shape {arr.shape}; expected ({size},)")
    return arr


@dataclass(frozen=True, eq=False)
class StateMap:
    """MuJoCo <-> Pinocchio conversion for one robot in one scene model.

    Attributes:
        index: where the robot sits in the scene model.
        q_joint: (22,) robot-local qpos index of each joint, JOINT_NAMES (Pinocchio) order.
        v_joint: (22,) robot-local dof index of each joint, JOINT_NAMES order.
    """

    index: RobotIndex
    q_joint: np.ndarray
    v_joint: np.ndarray

    @classmethod
    def from_index(cls, index: RobotIndex) -> StateMap:
        """Build the permutation from the scene addresses that ``index`` resolved by name."""
        q_joint = np.asarray(index.joint_qpos - index.qpos_adr, dtype=np.intp)
        v_joint = np.asarray(index.joint_dofs - index.qvel_adr, dtype=np.intp)
        q_joint.setflags(write=False)
        v_joint.setflags(write=False)
        return cls(index=index, q_joint=q_joint, v_joint=v_joint)

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = "robot/") -> StateMap:
        """Shortcut for ``StateMap.from_index(RobotIndex.from_model(model, prefix))``."""
        return cls.from_index(RobotIndex.from_model(model, prefix))

    # ------------------------------------------------------------------ configuration
    def q_to_pin(self, qpos: npt.ArrayLike) -> np.ndarray:
        """Pinocchio q (29,) from the robot's MuJoCo qpos block (29,); quaternion normalised."""
        qm = _check(qpos, NQ, "robot qpos")
        q = np.empty(NQ)
        q[0:3] = qm[0:3]
        quat = qm[3:7] / np.linalg.norm(qm[3:7])
        q[3:6] = quat[1:4]
        q[6] = quat[0]
        q[7:] = qm[self.q_joint]
        return q

    def q_to_mujoco(self, q: npt.ArrayLike) -> np.ndarray:
        """The robot's MuJoCo qpos block (29,) from Pinocchio q (29,)."""
        qp = _check(q, NQ, "Pinocchio q")
        qm = np.empty(NQ)
        qm[0:3] = qp[0:3]
        qm[3] = qp[6]
        qm[4:7] = qp[3:6]
        qm[self.q_joint] = qp[7:]
        return qm

    def rotation(self, q: npt.ArrayLike) -> np.ndarray:
        """Pelvis orientation R (pelvis to world, (3, 3)) from Pinocchio q."""
        qp = _check(q, NQ, "Pinocchio q")
        return quat_wxyz_to_matrix((qp[6], qp[3], qp[4], qp[5]))

    # ------------------------------------------------------------------ velocity space
    def velocity_map(self, q: npt.ArrayLike) -> np.ndarray:
        """T(q) (28, 28) with ν_pin = T ν_mj (ν_mj the robot's qvel block); T is orthogonal."""
        t = np.zeros((NV, NV))
        t[0:3, 0:3] = self.rotation(q).T
        t[3:6, 3:6] = np.eye(3)
        t[np.arange(6, NV), self.v_joint] = 1.0
        return t

    def v_to_pin(self, q: npt.ArrayLike, qvel: npt.ArrayLike) -> np.ndarray:
        """Pinocchio v (28,) from Pinocchio q and the robot's MuJoCo qvel block (28,)."""
        vm = _check(qvel, NV, "robot qvel")
        v = np.empty(NV)
        v[0:3] = self.rotation(q).T @ vm[0:3]
        v[3:6] = vm[3:6]
        v[6:] = vm[self.v_joint]
        return v

    def v_to_mujoco(self, q: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """The robot's MuJoCo qvel block (28,) from Pinocchio q and v (28,)."""
        vp = _check(v, NV, "Pinocchio v")
        vm = np.empty(NV)
        vm[0:3] = self.rotation(q) @ vp[0:3]
        vm[3:6] = vp[3:6]
        vm[self.v_joint] = vp[6:]
        return vm

    def force_to_mujoco(self, q: npt.ArrayLike, tau: npt.ArrayLike) -> np.ndarray:
        """Generalised force, Pinocchio (28,) -> MuJoCo dof block (28,): τ_mj = Tᵀ τ_pin."""
        tp = _check(tau, NV, "Pinocchio generalised force")
        return self.v_to_mujoco(q, tp)

    def force_to_pin(self, q: npt.ArrayLike, qfrc: npt.ArrayLike) -> np.ndarray:
        """Generalised force, MuJoCo dof block (28,) -> Pinocchio (28,): τ_pin = T τ_mj."""
        return self.v_to_pin(q, _check(qfrc, NV, "MuJoCo generalised force"))

    def acc_offset(self, q: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """δ (28,) in v̇_pin = T v̇_mj + δ: linear part −ω × v_lin [m/s²], zero elsewhere."""
        vp = _check(v, NV, "Pinocchio v")
        delta = np.zeros(NV)
        delta[0:3] = -np.cross(vp[3:6], vp[0:3])
        return delta

    def acc_to_pin(self, q: npt.ArrayLike, v: npt.ArrayLike, qacc: npt.ArrayLike) -> np.ndarray:
        """Pinocchio v̇ (28,) from q, v and the robot's MuJoCo qacc block (28,)."""
        am = _check(qacc, NV, "robot qacc")
        return self.v_to_pin(q, am) + self.acc_offset(q, v)

    def acc_to_mujoco(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> np.ndarray:
        """The robot's MuJoCo qacc block (28,) from Pinocchio q, v and v̇ (28,)."""
        ap = _check(a, NV, "Pinocchio acceleration")
        return self.v_to_mujoco(q, ap - self.acc_offset(q, v))

    # ------------------------------------------------------------------ MjData access
    def from_data(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio (q, v) of the robot in ``data`` (copies; ``data`` is not modified)."""
        q = self.q_to_pin(data.qpos[self.index.qpos_slice])
        return q, self.v_to_pin(q, data.qvel[self.index.qvel_slice])

    def to_data(self, q: npt.ArrayLike, v: npt.ArrayLike, data: mujoco.MjData) -> None:
        """Write Pinocchio (q, v) into the robot's blocks of ``data``.

        For setting the *initial* state only: during a run the robot moves only by torques.
        """
        data.qpos[self.index.qpos_slice] = self.q_to_mujoco(q)
        data.qvel[self.index.qvel_slice] = self.v_to_mujoco(q, v)

    def __repr__(self) -> str:
        return f"StateMap(prefix={self.index.prefix!r})"
