r"""The whole-body inverse-dynamics QP (TSID-like), solved by ProxSuite's dense solver.

Variables :math:`x = (\dot\nu, f)`: Pinocchio accelerations (nv) and the active contacts' forces
(:math:`\sum n_f`). With the floating-base/actuated split of the dynamics
:math:`M\dot\nu + h = S^\top\tau + J_f^\top f` (h includes joint damping, see
:mod:`~wbl_mujoco.control.kinematics`), τ is eliminated:

.. math::

    \min_x\ \tfrac12 \sum_i \|A_i\dot\nu - b_i\|^2_{W_i} + \tfrac{w_f}2\|f - f_{ref}\|^2
           + \tfrac{\epsilon}2\|\dot\nu\|^2

    \text{s.t.}\quad M_{b}\dot\nu - J_{f,b}^\top f = -h_b \quad \text{(6 floating-base rows)}

    J_c\dot\nu = -\dot J_c\nu - K_d J_c\nu \quad \text{(each active contact)}

    l_f \le C_f f \le u_f \quad \text{(friction pyramids, normal bands, grasp bounds)}

    \tau_{min} - h_j \le M_j\dot\nu - J_{f,j}^\top f \le \tau_{max} - h_j \quad \text{(torques)}

    \ddot q_{min}(q, \dot q) \le \ddot q \le \ddot q_{max}(q, \dot q)
    \quad \text{(joint position limits, optional box bounds)}

and :math:`\tau = M_j\dot\nu + h_j - J_{f,j}^\top f` [N m] from the actuated rows j.

One :class:`WholeBodyQP` is built per contact set (fixed dimensions), so the ProxSuite problem
is initialised once (``init``) and then updated and solved warm-started every tick. A failed
solve never raises: it is retried once from a fresh initialisation, then with gentler
joint-limit braking, then without the joint-limit box (torque bounds kept), then with the
torque and joint-limit bounds relaxed (optional), and only then are the previous torques
returned; every fallback is counted (:meth:`WholeBodyQP.solve`) and named in
:attr:`QPResult.fallback`.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from wbl_mujoco.control.contact import Contact, PointContact, SurfaceContact
from wbl_mujoco.control.joint_limits import joint_acceleration_bounds
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.proxqp_solver import INF, DenseProxQP
from wbl_mujoco.control.qp_result import QPResult
from wbl_mujoco.control.tasks.task import Task
from wbl_mujoco.exceptions import WblError

_LOG = logging.getLogger(__name__)
_INF = INF
_SOFTEN_FACTORS = (2.0, 4.0)  # joint-limit horizon multipliers of the feasibility retry


class WholeBodyQP:
    """The QP for one fixed set of active contacts.

    Args:
        nv: velocity dimension of the robot (28).
        contacts: the active contacts (their order fixes the force layout).
        torque_low, torque_high: (nv - 6,) actuator limits [N m].
        force_weight: :math:`w_f` [cost]/[N]².
        acc_regularisation: ε on ‖ν̇‖² (makes the Hessian positive definite).
        eps_abs: ProxSuite absolute tolerance.
        max_iter: ProxSuite outer (proximal) iteration cap.
        max_iter_in: ProxSuite inner iteration cap per outer iteration; with max_iter it bounds
            the time a failing solve can take (about 2 x 50 x 30 inner iterations).
        joint_limits: (q_min, q_max) (nv - 6,) joint position limits [rad], or None. They
            become ProxSuite box bounds on the joint accelerations,
            :math:`2(q_{min} - q - \\dot q T)/T^2 \\le \\ddot q \\le 2(q_{max} - q - \\dot q T)/T^2`
            with horizon T = ``limit_horizon`` [s], clipped to ±``max_joint_acc`` [rad/s²].
    """

    def __init__(
        self,
        nv: int,
        contacts: Sequence[Contact],
        torque_low: npt.ArrayLike,
        torque_high: npt.ArrayLike,
        force_weight: float = 1e-5,
        acc_regularisation: float = 1e-6,
        eps_abs: float = 1e-6,
        max_iter: int = 50,
        max_iter_in: int = 30,
        joint_limits: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
        limit_horizon: float = 0.02,
        max_joint_acc: float = 1000.0,
        relax_fallback: bool = True,
    ) -> None:
        self.relax_fallback = relax_fallback
        self.nv = nv
        self.nj = nv - 6
        self.contacts = tuple(contacts)
        names = [c.name for c in self.contacts]
        if len(set(names)) != len(names):
            raise WblError(f"whole-body QP: duplicate contact names {names}")
        self.tau_low = np.array(torque_low, dtype=np.float64)
        self.tau_high = np.array(torque_high, dtype=np.float64)
        if self.tau_low.shape != (self.nj,) or self.tau_high.shape != (self.nj,):
            raise WblError(f"whole-body QP: torque limits must have shape ({self.nj},)")
        self.nf = sum(c.force_dim for c in self.contacts)
        self.n = nv + self.nf
        self.n_eq = 6 + sum(c.motion_dim for c in self.contacts)
        n_force_in = sum(c.force_inequalities()[0].shape[0] for c in self.contacts)
        self.n_in = n_force_in + self.nj
        self.force_weight = float(force_weight)
        self.acc_regularisation = float(acc_regularisation)
        self.corner_fmin: float | None = None  # the contacts' own floors (set_corner_fmin)

        self._h = np.zeros((self.n, self.n))
        self._g = np.zeros(self.n)
        self._a = np.zeros((self.n_eq, self.n))
        self._b = np.zeros(self.n_eq)
        self._c = np.zeros((self.n_in, self.n))
        self._l = np.zeros(self.n_in)
        self._u = np.zeros(self.n_in)
        self._jf = np.zeros((self.nf, nv))
        self._f_ref = np.zeros(self.nf)
        self._force_slices: list[slice] = []
        # point contact name -> (contact, its force rows, its force columns, the normal its
        # rows hold here: a contact object may be shared with the QPs of other support sets)
        self._point_rows: dict[str, tuple[PointContact, slice, slice, np.ndarray]] = {}
        self._normal_rows: list[tuple[np.ndarray, float]] = []  # (rows, the contact's fmin)
        row, col = 0, nv
        for c in self.contacts:
            cf, lo, hi = c.force_inequalities()
            k = cf.shape[0]
            if isinstance(c, SurfaceContact):  # per corner 5 pyramid rows, the normal last
                self._normal_rows.append((row + 4 + 5 * np.arange(c.corners.shape[0]), c.fmin))
            self._c[row : row + k, col : col + c.force_dim] = cf
            self._l[row : row + k] = lo
            self._u[row : row + k] = hi
            self._force_slices.append(slice(col - nv, col - nv + c.force_dim))
            if isinstance(c, PointContact):
                self._point_rows[c.name] = (c, slice(row, row + k),
                                            slice(col, col + c.force_dim), c.normal.copy())
            row += k
            col += c.force_dim
        self._tau_rows = slice(n_force_in, self.n_in)
        # Regularisation blocks of the Hessian never change.
        self._h_reg = np.zeros((self.n, self.n))
        self._h_reg[:nv, :nv] = self.acc_regularisation * np.eye(nv)
        self._h_reg[nv:, nv:] = self.force_weight * np.eye(self.nf)

        self._box = joint_limits is not None
        self._l_box = np.full(self.n, -_INF)
        self._u_box = np.full(self.n, _INF)
        if joint_limits is not None:
            self._q_min = np.array(joint_limits[0], dtype=np.float64)
            self._q_max = np.array(joint_limits[1], dtype=np.float64)
            if self._q_min.shape != (self.nj,) or self._q_max.shape != (self.nj,):
                raise WblError(f"whole-body QP: joint limits must have shape ({self.nj},)")
        self.limit_horizon = float(limit_horizon)
        self.max_joint_acc = float(max_joint_acc)
        self._solver = DenseProxQP(
            self.n, self.n_eq, self.n_in, self._box, eps_abs, max_iter, max_iter_in
        )
        self.failures = 0
        self.relaxed = 0
        self.softened = 0
        self.unboxed = 0
        self.solves = 0
        self._last_tau: np.ndarray | None = None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.contacts)

    def set_force_reference(self, mass: float, gravity: float = 9.81) -> None:
        """f_ref: the weight mg shared equally by the surface contacts' corners (hands: 0)."""
        self._f_ref[:] = 0.0
        surfaces = [c for c in self.contacts if isinstance(c, SurfaceContact)]
        corners = sum(c.corners.shape[0] for c in surfaces)
        for c, sl in zip(self.contacts, self._force_slices, strict=True):
            if isinstance(c, SurfaceContact) and corners:
                per = mass * gravity / corners
                self._f_ref[sl] = np.tile(per * c.normal, c.corners.shape[0])

    def set_corner_fmin(self, fmin: float | None) -> None:
        """Least normal force [N] of every surface contact's corners (None: each contact's
        own ``fmin``): a floor that keeps a lightly loaded sole pressed on its tread."""
        if fmin == self.corner_fmin:
            return
        for rows, own in self._normal_rows:
            self._l[rows] = own if fmin is None else fmin
        self.corner_fmin = fmin

    def set_contact_normal(self, name: str, normal: npt.ArrayLike) -> None:
        """Turn the unilateral point contact ``name``'s friction pyramid to ``normal`` (world)
        and rewrite its force rows (:meth:`PointContact.set_normal`; the contact set and the
        problem's dimensions stay)."""
        entry = self._point_rows.get(name)
        if entry is None:
            raise WblError(f"whole-body QP: no point contact {name!r} in {self.names}")
        contact, rows, cols, held = entry
        n = np.asarray(normal, dtype=np.float64)
        if n.shape == held.shape and np.array_equal(n, held):
            return  # this QP's rows already hold it (the nominal normal, tick after tick)
        contact.set_normal(n)
        self._c[rows, cols] = contact.force_inequalities()[0]
        held[:] = contact.normal

    def set_previous_torques(self, tau: npt.ArrayLike) -> None:
        """Torques used by the fallback when the first solve of this QP fails."""
        self._last_tau = np.array(tau, dtype=np.float64)

    def _assemble(self, kin: RobotKinematics, tasks: Sequence[Task]) -> None:
        nv = self.nv
        m, bias = kin.mass_matrix, kin.bias
        h, g = self._h, self._g
        h[:] = self._h_reg
        g[:nv] = 0.0
        g[nv:] = -self.force_weight * self._f_ref
        hvv = h[:nv, :nv]
        gv = g[:nv]
        for task in tasks:
            if not task.enabled:
                continue
            a, b, w = task.compute_qp_objective(kin)
            aw = a.T * w
            hvv += aw @ a
            gv -= aw @ b
        # equality: floating base rows, then contact motion rows
        a_eq, b_eq = self._a, self._b
        a_eq[0:6, :nv] = m[0:6]
        b_eq[0:6] = -bias[0:6]
        row, frow = 6, 0
        jf = self._jf
        for c in self.contacts:
            jc, rhs = c.motion_rows(kin.model, kin.data, kin.v)
            md = c.motion_dim
            a_eq[row : row + md, :nv] = jc
            b_eq[row : row + md] = rhs
            jf[frow : frow + c.force_dim] = c.force_jacobian(kin.data, jc)
            row += md
            frow += c.force_dim
        a_eq[0:6, nv:] = -jf[:, 0:6].T
        # torque rows
        tr = self._tau_rows
        self._c[tr, :nv] = m[6:]
        self._c[tr, nv:] = -jf[:, 6:].T
        self._l[tr] = self.tau_low - bias[6:]
        self._u[tr] = self.tau_high - bias[6:]
        if self._box:
            lo, hi = joint_acceleration_bounds(
                kin.q[7:], kin.v[6:], self._q_min, self._q_max, self.limit_horizon,
                self.max_joint_acc,
            )
            self._l_box[6:nv] = lo
            self._u_box[6:nv] = hi

    def _attempt(self, reinit: bool, closest: bool = False) -> tuple[bool, str, int]:
        data = (self._h, self._g, self._a, self._b, self._c, self._l, self._u,
                self._l_box, self._u_box)
        return self._solver.solve(data, reinit=reinit, closest=closest)

    def _soften_limits(self, kin: RobotKinematics) -> tuple[bool, str, int]:
        """Retry with the joint-limit braking horizon 2x and 4x longer (every constraint kept,
        the braking gentler): near a joint limit in a closed chain (both feet and a grasp) the
        short-horizon braking can contradict the contact and torque rows."""
        out: tuple[bool, str, int] = (False, "", 0)
        for factor in _SOFTEN_FACTORS:
            lo, hi = joint_acceleration_bounds(
                kin.q[7:], kin.v[6:], self._q_min, self._q_max, factor * self.limit_horizon,
                self.max_joint_acc,
            )
            self._l_box[6:self.nv] = lo
            self._u_box[6:self.nv] = hi
            out = self._attempt(reinit=True)
            if out[0]:
                self.softened += 1
                return out
        return out

    def _drop_box(self) -> tuple[bool, str, int]:
        """Retry without the joint-limit box, the torque bounds kept. The box is a braking
        heuristic on top of MuJoCo's own joint limits; a stance joint moving fast toward its
        limit (a foot rolling onto its edge: the ankle roll at 6.7 rad/s, 0.5 rad from the
        limit, human_flat) asks a braking the contacts and torque limits cannot give, and the
        relaxed solution then lies within every torque limit."""
        self._l_box[:] = -_INF
        self._u_box[:] = _INF
        out = self._attempt(reinit=True)
        if out[0]:
            self.unboxed += 1
        return out

    def _relax(self) -> None:
        """Drop the torque rows' bounds and the joint-limit box (MuJoCo clips the torques)."""
        self._l[self._tau_rows] = -_INF
        self._u[self._tau_rows] = _INF
        self._l_box[:] = -_INF
        self._u_box[:] = _INF

    def solve(self, kin: RobotKinematics, tasks: Sequence[Task]) -> QPResult:
        """Assemble at the state held by ``kin`` and solve; never raises on solver failure.

        Cascade: warm-started solve; on failure a cold re-initialised solve; then the same
        problem with the joint-limit braking horizon 2x and 4x longer (:attr:`softened`); then
        without the joint-limit box, every torque bound kept (:attr:`unboxed`; the box is a
        braking heuristic over MuJoCo's own limits, see :meth:`_drop_box`); then the relaxed
        problem (no torque or joint-limit bounds, and ProxSuite's closest-primal-feasible
        solution if even that is infeasible; skipped without ``relax_fallback``); then the
        previous torques. Anything but the first four counts as a failure (:attr:`failures`;
        :attr:`relaxed` counts the relaxed solves) and is logged.
        """
        t0 = time.perf_counter()
        self._assemble(kin, tasks)
        t1 = time.perf_counter()
        self.solves += 1
        ok, status, iters = self._attempt(reinit=False)
        if not ok:
            ok, status, iters = self._attempt(reinit=True)
        if not ok and self._box:
            ok, status, iters = self._soften_limits(kin)
        unboxed = False
        if not ok and self._box:
            ok, status, iters = self._drop_box()
            unboxed = ok
        fallback = "no joint-limit box" if unboxed else None
        if not ok:
            first_status = status
            relaxed_ok = False
            if self.relax_fallback:
                self._relax()
                relaxed_ok, status, iters = self._attempt(reinit=True, closest=True)
            self.failures += 1
            if relaxed_ok:
                self.relaxed += 1
                fallback = "relaxed (no torque or joint-limit bounds)"
                if status != "PROXQP_SOLVED":
                    fallback = "relaxed (closest primal-feasible, no torque/joint bounds)"
            else:
                fallback = "previous torques"
            _LOG.warning(
                "whole-body QP %s failed (%s); using %s", self.names, first_status, fallback
            )
        t2 = time.perf_counter()
        nv = self.nv
        if fallback != "previous torques":
            x = self._solver.x
            dv, f = x[:nv], x[nv:]
            tau = kin.mass_matrix[6:] @ dv + kin.bias[6:] - self._jf[:, 6:].T @ f
            self._last_tau = tau
            forces = {
                c.name: f[sl].copy()
                for c, sl in zip(self.contacts, self._force_slices, strict=True)
            }
            return QPResult(tau, dv, forces, ok, status, iters, t1 - t0, t2 - t1, fallback)
        if self._last_tau is None:
            self._last_tau = np.clip(kin.bias[6:], self.tau_low, self.tau_high)
            fallback = "gravity/bias torques (no previous solution)"
        return QPResult(
            self._last_tau.copy(), np.zeros(nv), {}, False, status, iters, t1 - t0, t2 - t1,
            fallback,
        )

    def __repr__(self) -> str:
        return (
            f"WholeBodyQP(contacts={self.names}, n={self.n}, n_eq={self.n_eq}, "
            f"n_in={self.n_in}, failures={self.failures}/{self.solves})"
        )
