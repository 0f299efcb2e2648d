r"""Rigid contacts of the whole-body QP: a foot sole (four corner forces) and a point (a hand).

Every quantity is in the world frame, or, for frame Jacobians, in Pinocchio's
``LOCAL_WORLD_ALIGNED`` frame (origin at the contact frame, axes of the world). A contact owns

- its *motion* rows: the contact frame does not accelerate,

  .. math:: J_c \dot\nu + \dot J_c \nu = -K_d J_c \nu \quad [m/s^2],\ [rad/s^2]

  with :math:`J_c` (m × nv) and :math:`\dot J_c \nu` the classical acceleration of the frame at
  :math:`\dot\nu = 0` (the drift), and :math:`K_d \geq 0` a small velocity damping (MuJoCo's
  contacts are soft, so no position feedback by default);
- its *force* variables f (nf,) [N] and their generalised force :math:`J_f^\top f`, with
  :math:`J_f` (nf × nv);
- its *force inequalities* :math:`l \le C_f f \le u` (constant for a fixed contact normal).

A :class:`SurfaceContact` (a flat foot) has a 6-row motion constraint on the sole frame and
12 force variables, one 3-D force per sole corner :math:`c_i` (offset :math:`r_i = R c_i` from the
sole origin, world axes), so :math:`J_f = W^\top J_c` with the wrench generator

.. math:: W = \begin{bmatrix} I & \cdots & I \\ [r_1]_\times & \cdots & [r_4]_\times \end{bmatrix}.

Each corner force lies in the inner linearised friction pyramid
:math:`|f \cdot t_k| \le (\mu/\sqrt{2})\, f \cdot n` and in the normal band
:math:`f_{min} \le f \cdot n \le f_{max}`. A :class:`PointContact` (a hand on a handle) has 3
motion rows and one 3-D force; bilateral (a grasp, each component in :math:`[-f_{max}, f_{max}]`)
or unilateral (friction pyramid and normal band, like a corner).
"""

from __future__ import annotations

import abc

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from wbl_mujoco.exceptions import WblError

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _tangents(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents (t1, t2) with (t1, t2, n) right-handed."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(helper, normal)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(normal, t1)


def pyramid_rows(normal: np.ndarray, mu: float, fmin: float, fmax: float) -> tuple[np.ndarray, ...]:
    r"""Rows (C (5, 3), l (5,), u (5,)) of one 3-D force's friction pyramid and normal band.

    Rows 0-3: :math:`\pm t_k \cdot f - (\mu/\sqrt 2) n \cdot f \le 0`; row 4:
    :math:`f_{min} \le n \cdot f \le f_{max}` [N].
    """
    t1, t2 = _tangents(normal)
    mu_in = mu / np.sqrt(2.0)
    c = np.vstack([t1 - mu_in * normal, -t1 - mu_in * normal, t2 - mu_in * normal,
                   -t2 - mu_in * normal, normal])
    lower = np.array([-np.inf, -np.inf, -np.inf, -np.inf, fmin])
    upper = np.array([0.0, 0.0, 0.0, 0.0, fmax])
    return c, lower, upper


class Contact(abc.ABC):
    """A rigid contact of the QP (see the module docstring for the maths).

    Attributes:
        name: label used in logs and by the contact set (e.g. ``"left_foot"``).
        frame: Pinocchio frame id of the contact frame.
        motion_dim: number of motion rows m.
        force_dim: number of force variables nf.
        kd: velocity damping of the motion rows [1/s].
    """

    name: str
    frame: int
    motion_dim: int
    force_dim: int
    kd: float

    def motion_rows(
        self, model: pin.Model, data: pin.Data, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Motion rows ``(J_c (m, nv), rhs (m,))`` with :math:`J_c \\dot\\nu = rhs`.

        Requires ``data`` to hold ``computeJointJacobians`` + ``updateFramePlacements`` at q
        and ``forwardKinematics(q, v, 0)`` (drift accelerations), see
        :class:`~wbl_mujoco.control.kinematics.RobotKinematics`.
        """
        m = self.motion_dim
        jc = pin.getFrameJacobian(model, data, self.frame, _LWA)[:m]
        acc = pin.getFrameClassicalAcceleration(model, data, self.frame, _LWA).vector
        rhs = -acc[:m] - self.kd * (jc @ v)
        return jc, rhs

    @abc.abstractmethod
    def force_jacobian(self, data: pin.Data, jc: np.ndarray) -> np.ndarray:
        """:math:`J_f` (nf, nv): the generalised force of f is :math:`J_f^\\top f` [N], [N m]."""

    @abc.abstractmethod
    def force_inequalities(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(C_f (k, nf), l (k,), u (k,)): constant force bounds, :math:`l \\le C_f f \\le u`."""

    @abc.abstractmethod
    def normal_force(self, f: np.ndarray) -> float:
        """Total force along the contact normal [N] of a force vector f (nf,)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r}, frame={self.frame}, nf={self.force_dim})"


class SurfaceContact(Contact):
    """A flat sole: 6-D no-motion constraint of the sole frame, one 3-D force per corner.

    Args:
        name: contact label.
        frame: Pinocchio frame id of the sole frame (origin on the sole plane).
        corners: (k, 3) corner contact points in the sole frame [m] (k = 4 for the feet).
        mu: Coulomb friction coefficient (the pyramid uses μ/√2, inside the cone).
        fmin: minimum normal force per corner [N] (> 0 keeps every corner loaded).
        fmax: maximum normal force per corner [N].
        normal: contact normal in the world (unit; default +z, flat ground).
        kd: motion-row velocity damping [1/s].
    """

    min_corners = 3  # a surface: three corners or more span the sole

    def __init__(
        self,
        name: str,
        frame: int,
        corners: npt.ArrayLike,
        mu: float = 0.7,
        fmin: float = 1.0,
        fmax: float = 1500.0,
        normal: npt.ArrayLike = (0.0, 0.0, 1.0),
        kd: float = 0.0,
    ) -> None:
        c = np.asarray(corners, dtype=np.float64)
        k_min = self.min_corners
        if c.ndim != 2 or c.shape[1] != 3 or c.shape[0] < k_min:
            raise WblError(f"contact {name!r}: corners must have shape (k>={k_min}, 3), "
                           f"got {c.shape}")
        if mu <= 0.0 or not 0.0 <= fmin < fmax or kd < 0.0:
            raise WblError(f"contact {name!r}: need mu > 0, 0 <= fmin < fmax, kd >= 0")
        n = np.asarray(normal, dtype=np.float64)
        self.name = name
        self.frame = frame
        self.corners = c.copy()
        self._corners_t = np.ascontiguousarray(c.T)
        self.normal = n / np.linalg.norm(n)
        self.mu = float(mu)
        self.fmin = float(fmin)
        self.fmax = float(fmax)
        self.kd = float(kd)
        self.motion_dim = 6
        self.force_dim = 3 * c.shape[0]
        self._generator = np.zeros((6, self.force_dim))
        for i in range(c.shape[0]):
            self._generator[0:3, 3 * i : 3 * i + 3] = np.eye(3)
        rows, lower, upper = pyramid_rows(self.normal, self.mu, self.fmin, self.fmax)
        k = c.shape[0]
        self._c = np.zeros((5 * k, self.force_dim))
        for i in range(k):
            self._c[5 * i : 5 * i + 5, 3 * i : 3 * i + 3] = rows
        self._l = np.tile(lower, k)
        self._u = np.tile(upper, k)

    def generator(self, data: pin.Data) -> np.ndarray:
        """W (6, nf): wrench at the sole origin (world axes) of the corner forces.

        The lower rows hold the blocks :math:`[r_i]_\\times`, r_i = R c_i (world axes).
        """
        rx, ry, rz = data.oMf[self.frame].rotation @ self._corners_t
        w = self._generator
        w[3, 1::3], w[3, 2::3] = -rz, ry
        w[4, 0::3], w[4, 2::3] = rz, -rx
        w[5, 0::3], w[5, 1::3] = -ry, rx
        return w

    def force_jacobian(self, data: pin.Data, jc: np.ndarray) -> np.ndarray:
        return self.generator(data).T @ jc

    def force_inequalities(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._c, self._l, self._u

    def normal_force(self, f: np.ndarray) -> float:
        return float(np.sum(f.reshape(-1, 3) @ self.normal))

    def corner_positions(self, data: pin.Data) -> np.ndarray:
        """(k, 3) world positions of the corners [m] (``data`` after updateFramePlacements)."""
        pose = data.oMf[self.frame]
        return (pose.rotation @ self.corners.T).T + pose.translation


class ToeContact(SurfaceContact):
    r"""A heel-off sole: the foot rests on its toe edge and may pitch about it.

    The frame is the toe frame (origin at the middle of the toe edge, axes of the sole:
    :math:`e_y` the edge's direction); the forces are those of the two toe corners, as in
    :class:`SurfaceContact`. The motion rows keep the toe edge fixed, 5 rows instead of 6:

    .. math:: J_{lin} \dot\nu = -a_{lin}, \qquad
              e_x^\top J_{ang} \dot\nu = -e_x^\top \alpha, \quad
              e_z^\top J_{ang} \dot\nu = -e_z^\top \alpha

    (:math:`a_{lin}, \alpha` the frame's drift accelerations, world axes, :math:`e_x, e_z` the
    sole's axes in the world; with :math:`\omega \cdot e_x = 0` held, :math:`\dot e_x = \omega
    \times e_x` adds nothing). The pitch about :math:`e_y` is free: the heel rises, which a
    flat stance foot at its dorsiflexion limit cannot do.
    """

    min_corners = 2  # an edge: the two toe corners

    def __init__(self, name: str, frame: int, corners: npt.ArrayLike, mu: float = 0.7,
                 fmin: float = 1.0, fmax: float = 1500.0,
                 normal: npt.ArrayLike = (0.0, 0.0, 1.0), kd: float = 0.0) -> None:
        super().__init__(name, frame, corners, mu=mu, fmin=fmin, fmax=fmax, normal=normal,
                         kd=kd)
        self.motion_dim = 5
        self._j6: np.ndarray | None = None
        # row selector [I 0; 0 e_x^T; 0 e_z^T] (6 -> 5); its angular rows follow the sole
        self._sel = np.zeros((5, 6))
        self._sel[0:3, 0:3] = np.eye(3)

    def motion_rows(
        self, model: pin.Model, data: pin.Data, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        j6 = pin.getFrameJacobian(model, data, self.frame, _LWA)
        acc = pin.getFrameClassicalAcceleration(model, data, self.frame, _LWA).vector
        rot = data.oMf[self.frame].rotation
        sel = self._sel
        sel[3, 3:6] = rot[:, 0]
        sel[4, 3:6] = rot[:, 2]
        jc = sel @ j6
        self._j6 = j6
        return jc, -(sel @ acc) - self.kd * (jc @ v)

    def force_jacobian(self, data: pin.Data, jc: np.ndarray) -> np.ndarray:
        # the corner forces act through the toe frame's full 6-D Jacobian (jc has 5 rows)
        if self._j6 is None:
            raise WblError(f"contact {self.name!r}: motion_rows before force_jacobian")
        return self.generator(data).T @ self._j6


class PointContact(Contact):
    """A point (hand) contact: 3 no-motion rows of the frame origin and one 3-D force.

    Args:
        name: contact label.
        frame: Pinocchio frame id of the contact point (e.g. a grasp site).
        bilateral: True for a grasp (each force component in [-fmax, fmax]); False for a push on
            a surface (friction pyramid about ``normal`` and normal band [fmin, fmax]).
        mu: friction coefficient (unilateral only).
        fmin: minimum normal force [N] (unilateral only).
        fmax: force bound [N].
        normal: surface normal in the world (unilateral only).
        kd: motion-row velocity damping [1/s].
    """

    def __init__(
        self,
        name: str,
        frame: int,
        bilateral: bool = True,
        mu: float = 0.7,
        fmin: float = 0.0,
        fmax: float = 800.0,
        normal: npt.ArrayLike = (0.0, 0.0, 1.0),
        kd: float = 0.0,
    ) -> None:
        if fmax <= 0.0 or fmin < 0.0 or fmin >= fmax or mu <= 0.0 or kd < 0.0:
            raise WblError(f"contact {name!r}: need mu > 0, 0 <= fmin < fmax, kd >= 0")
        n = np.asarray(normal, dtype=np.float64)
        self.name = name
        self.frame = frame
        self.bilateral = bool(bilateral)
        self.normal = n / np.linalg.norm(n)
        self.kd = float(kd)
        self.motion_dim = 3
        self.force_dim = 3
        if self.bilateral:
            self._c = np.eye(3)
            self._l = np.full(3, -float(fmax))
            self._u = np.full(3, float(fmax))
        else:
            self._c, self._l, self._u = pyramid_rows(self.normal, mu, fmin, fmax)
        self._mu = float(mu)

    def set_normal(self, normal: npt.ArrayLike) -> None:
        """Turn a unilateral contact's friction pyramid to the surface normal ``normal``
        (world, normalised here); the normal band keeps its bounds. A push on a round rail
        meets it where the hand lands, not on its top line, so the surface there sets which
        forces hold (:meth:`~wbl_mujoco.control.controller.WholeBodyController.set_push_normal`).
        """
        if self.bilateral:
            raise WblError(f"contact {self.name!r}: a bilateral contact has no normal")
        n = np.asarray(normal, dtype=np.float64)
        norm = float(np.linalg.norm(n))
        if not norm > 1e-9 or not np.isfinite(norm):
            raise WblError(f"contact {self.name!r}: normal must be a finite nonzero vector")
        self.normal = n / norm
        self._c, _, _ = pyramid_rows(self.normal, self._mu, self._l[4], self._u[4])

    def force_jacobian(self, data: pin.Data, jc: np.ndarray) -> np.ndarray:
        return jc

    def force_inequalities(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._c, self._l, self._u

    def normal_force(self, f: np.ndarray) -> float:
        return float(f @ self.normal)
