"""Mode (d): the modified multi-contact model, MMCM (paper Section V).

Stance foot at p_1 plus one hand on a side rail at p_2 (world frame [m], both contact normals
+z). As in the paper the vertical CoM acceleration a_z [m/s^2] is a known constant over the
step, so the resultant vertical force is sum_i f_iz = m (g + a_z), and k_z is neglected. The
sagittal law is the pendulum over the stance foot carrying that constant vertical load,

.. math:: \\ddot x = \\omega_m^2 (x - x_f), \\qquad \\omega_m = \\sqrt{(g + a_z) / z_{apex}},

(closed form as the PIPM, apex velocity sqrt(2E) over the foot). The contact forces
u = (f_1, f_2) in R^6 that realise the CoM motion are chosen by a linear program: the
centroidal wrench m (xdd, ydd, g + a_z) = f_1 + f_2 and zero rate of the angular momentum
about x and y, sum_i (p_i - c) x f_i = 0, with each f_i in the linearised friction cone
(4-facet pyramid |f_ix|, |f_iy| <= mu/sqrt(2) f_iz). :meth:`contact_forces` maximises the
smallest cone margin; :meth:`max_acceleration` maximises the sagittal CoM acceleration the
cones allow, the headroom the step needs for a huge rise or drop.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from scipy.optimize import linprog

from wbl_mujoco.phase_space.errors import ModeNotConfigured, PlanError
from wbl_mujoco.phase_space.geometry import GRAVITY
from wbl_mujoco.phase_space.pipm import PIPM
from wbl_mujoco.spec.vocabulary import Mode


class ContactForces(NamedTuple):
    """Forces on the robot [N], world frame: ``foot`` (3,), ``hand`` (3,); ``margin`` [N] is
    the smallest distance to a facet of the linearised cones."""

    foot: np.ndarray
    hand: np.ndarray
    margin: float


def _cone_rows(mu_lin: float, col: int, n: int) -> np.ndarray:
    """Rows G with G f <= 0 for the pyramid |f_x|, |f_y| <= mu_lin f_z of contact ``col``."""
    rows = np.zeros((4, n))
    for r, (i, s) in enumerate(((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0))):
        rows[r, 3 * col + i] = s
        rows[r, 3 * col + 2] = -mu_lin
    return rows


class MMCM(PIPM):
    """Leg + one arm contact with a constant vertical acceleration ``a_z`` [m/s^2]."""

    mode = Mode.MMCM

    def __init__(self) -> None:
        super().__init__()
        self._a_z: float | None = None
        self._contacts: tuple[np.ndarray, np.ndarray] | None = None
        self._mass = 60.0
        self._mu = 0.8

    def set_vertical(self, foot: float, z_apex: float, a_z: float, g: float = GRAVITY) -> None:
        """Foot x [m], CoM height over the foot at the apex z_apex [m] > 0 and the constant
        vertical acceleration a_z [m/s^2] (> -g); sets omega_m = sqrt((g + a_z) / z_apex)."""
        if not (z_apex > 0.0 and a_z > -g):
            raise ValueError(f"MMCM: need z_apex > 0 and a_z > -g, got {z_apex}, {a_z}")
        self._a_z = float(a_z)
        self.set_parameters(foot, math.sqrt((g + a_z) / z_apex))

    def set_vertical_acceleration(self, a_z: float) -> None:
        """The step's constant vertical CoM acceleration a_z [m/s^2] (> -g), keeping omega."""
        if not a_z > -GRAVITY:
            raise ValueError(f"MMCM: a_z must be > -g, got {a_z}")
        self._a_z = float(a_z)

    def set_contacts(self, foot: npt.ArrayLike, hand: npt.ArrayLike, mass: float,
                     mu: float) -> None:
        """Contact points p_1 (foot) and p_2 (hand on the rail) [m], robot mass [kg] > 0 and
        friction coefficient mu > 0 of both contacts."""
        p1 = np.asarray(foot, dtype=float).reshape(3)
        p2 = np.asarray(hand, dtype=float).reshape(3)
        if not (mass > 0.0 and mu > 0.0):
            raise ValueError(f"MMCM: mass and mu must be > 0, got {mass}, {mu}")
        self._contacts = (p1.copy(), p2.copy())
        self._mass, self._mu = float(mass), float(mu)

    @property
    def a_z(self) -> float:
        return self._require("vertical acceleration", self._a_z)

    def _lp_data(self, com: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        if self._contacts is None:
            raise ModeNotConfigured("MMCM", "contacts")
        c = np.asarray(com, dtype=float).reshape(3)
        a_eq = np.zeros((5, 6))
        for i, p in enumerate(self._contacts):
            r = p - c
            a_eq[0:3, 3 * i:3 * i + 3] = np.eye(3)
            # (r x f)_x = r_y f_z - r_z f_y ; (r x f)_y = r_z f_x - r_x f_z
            a_eq[3, 3 * i + 1], a_eq[3, 3 * i + 2] = -r[2], r[1]
            a_eq[4, 3 * i + 0], a_eq[4, 3 * i + 2] = r[2], -r[0]
        g_rows = np.vstack([_cone_rows(self._mu / math.sqrt(2.0), i, 6) for i in range(2)])
        return a_eq, g_rows

    def contact_forces(self, com: npt.ArrayLike, xdd: float, ydd: float) -> ContactForces:
        """Forces (foot, hand) [N] for CoM position ``com`` [m] and accelerations xdd, ydd
        [m/s^2] (zdd = a_z), maximising the smallest cone margin. Raises PlanError when no
        force pair inside the cones exists."""
        a_eq, g_rows = self._lp_data(com)
        m = self._mass
        b_eq = np.array([m * xdd, m * ydd, m * (GRAVITY + self.a_z), 0.0, 0.0])
        # variables (f1, f2, t): maximise t with G f + t <= 0 and -f_z + t <= 0
        g_t = np.hstack([g_rows, np.ones((8, 1))])
        z_rows = np.zeros((2, 7))
        z_rows[0, 2] = z_rows[1, 5] = -1.0
        z_rows[:, 6] = 1.0
        res = linprog(
            c=np.r_[np.zeros(6), -1.0], A_ub=np.vstack([g_t, z_rows]), b_ub=np.zeros(10),
            A_eq=np.hstack([a_eq, np.zeros((5, 1))]), b_eq=b_eq,
            bounds=[(None, None)] * 6 + [(None, m * GRAVITY)], method="highs",
        )
        if res.status != 0 or res.x[6] < -1e-6:
            raise PlanError(f"MMCM: no contact forces inside the friction cones for "
                            f"xdd={xdd:.3f}, ydd={ydd:.3f} m/s^2 at CoM {np.round(com, 3)}")
        return ContactForces(res.x[0:3].copy(), res.x[3:6].copy(), float(res.x[6]))

    def max_acceleration(self, com: npt.ArrayLike, ydd: float = 0.0,
                         direction: float = 1.0) -> float:
        """Largest direction * xdd [m/s^2] the cones allow at CoM position ``com`` [m]."""
        a_eq, g_rows = self._lp_data(com)
        m = self._mass
        # variables (f1, f2, xdd)
        a_eq7 = np.hstack([a_eq, np.zeros((5, 1))])
        a_eq7[0, 6] = -m
        b_eq = np.array([0.0, m * ydd, m * (GRAVITY + self.a_z), 0.0, 0.0])
        z_rows = np.zeros((2, 7))
        z_rows[0, 2] = z_rows[1, 5] = -1.0
        res = linprog(
            c=np.r_[np.zeros(6), -float(np.sign(direction) or 1.0)],
            A_ub=np.vstack([np.hstack([g_rows, np.zeros((8, 1))]), z_rows]), b_ub=np.zeros(10),
            A_eq=a_eq7, b_eq=b_eq, bounds=[(None, None)] * 6 + [(-50.0, 50.0)], method="highs",
        )
        if res.status != 0:
            raise PlanError(f"MMCM: no feasible contact forces at CoM {np.round(com, 3)}")
        return float(np.sign(direction) or 1.0) * float(res.x[6])

    def _describe(self) -> str:
        base = super()._describe()
        return base + (f"a_z={self._a_z:.3f}, " if self._a_z is not None else "")
