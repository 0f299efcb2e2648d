r"""One Pinocchio evaluation per control tick, shared by the contacts and the tasks.

:meth:`RobotKinematics.update` runs, at the measured Pinocchio state (q, ν):

- ``computeAllTerms``: the joint-space mass matrix M(q) (armature included), the nonlinear
  effects h(q, ν) (Coriolis, centrifugal, gravity), the joint Jacobians, the placements;
- ``computeCentroidalMapTimeVariation``: the centroidal momentum matrix :math:`A_g` (6, nv),
  :math:`h_g = A_g \nu` (linear [kg m/s], angular [kg m²/s] about the CoM, world axes) and
  :math:`\dot A_g`; so :math:`J_{com} = A_g^{lin}/m` and the CoM drift
  :math:`\dot J_{com}\nu = \dot A_g^{lin}\nu/m`;
- ``forwardKinematics(q, ν, 0)`` + ``updateFramePlacements``: frame placements and the frame
  *drift* accelerations (classical acceleration at :math:`\dot\nu = 0`).

MuJoCo applies joint damping as a passive force :math:`-D\dot q`; :attr:`bias` adds it to h, so
the dynamics the QP enforces are :math:`M\dot\nu + h + D\nu = S^\top\tau + J_f^\top f`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


class RobotKinematics:
    """Dynamics and kinematics quantities of one robot state (reused buffers).

    Attributes:
        model, data: the Pinocchio model and its data (filled by :meth:`update`).
        q (nq,), v (nv,): the state of the last update (Pinocchio layout).
        mass_matrix (nv, nv): symmetric M(q).
        bias (nv,): h(q, ν) + D ν [N], [N m].
        mass: total mass [kg].
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = model
        self.data = model.createData()
        self.nv = model.nv
        self.mass = float(pin.computeTotalMass(model))
        self.damping = np.array(model.damping, dtype=np.float64)
        self.q = pin.neutral(model)
        self.v = np.zeros(model.nv)
        self.mass_matrix = np.zeros((model.nv, model.nv))
        self.bias = np.zeros(model.nv)
        self._zero = np.zeros(model.nv)

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Evaluate everything at (q, v) (Pinocchio layout)."""
        model, data = self.model, self.data
        self.q[:] = q
        self.v[:] = v
        pin.computeAllTerms(model, data, q, v)
        m = data.M
        self.mass_matrix[:] = np.triu(m) + np.triu(m, 1).T
        np.multiply(self.damping, v, out=self.bias)
        self.bias += data.nle
        pin.computeCentroidalMapTimeVariation(model, data, q, v)
        pin.forwardKinematics(model, data, q, v, self._zero)
        pin.updateFramePlacements(model, data)

    # ------------------------------------------------------------------ centroidal
    @property
    def com(self) -> np.ndarray:
        """CoM position [m] (3,), world."""
        return self.data.com[0]

    def com_jacobian(self) -> np.ndarray:
        """:math:`J_{com}` (3, nv) [m/s per unit ν]."""
        return self.data.Ag[:3] / self.mass

    def com_velocity(self) -> np.ndarray:
        """CoM velocity [m/s] (3,), world."""
        return self.data.hg.linear / self.mass

    def com_drift(self) -> np.ndarray:
        """:math:`\\dot J_{com}\\nu` [m/s²] (3,)."""
        return self.data.dAg[:3] @ self.v / self.mass

    def centroidal_matrix(self) -> np.ndarray:
        """:math:`A_g` (6, nv): linear then angular centroidal momentum per unit ν."""
        return self.data.Ag

    def centroidal_momentum(self) -> np.ndarray:
        """:math:`h_g` (6,) = (linear [kg m/s], angular [kg m²/s] about the CoM)."""
        return self.data.hg.vector

    def centroidal_drift(self) -> np.ndarray:
        """:math:`\\dot A_g \\nu` (6,)."""
        return self.data.dAg @ self.v

    # ------------------------------------------------------------------ frames
    def frame_jacobian(self, frame: int) -> np.ndarray:
        """(6, nv) Jacobian of frame ``frame``, LOCAL_WORLD_ALIGNED (linear, angular)."""
        return pin.getFrameJacobian(
            self.model, self.data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )

    def frame_drift(self, frame: int) -> np.ndarray:
        """(6,) classical acceleration of ``frame`` at zero ν̇ (world axes) [m/s²], [rad/s²]."""
        return pin.getFrameClassicalAcceleration(
            self.model, self.data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        ).vector

    def frame_velocity(self, frame: int) -> np.ndarray:
        """(6,) velocity of ``frame``, world axes (origin linear velocity, angular)."""
        return pin.getFrameVelocity(
            self.model, self.data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        ).vector

    def frame_pose(self, frame: int) -> pin.SE3:
        """Placement of ``frame`` in the world."""
        return self.data.oMf[frame]

    def __repr__(self) -> str:
        return f"RobotKinematics(nv={self.nv}, mass={self.mass:.2f} kg)"
