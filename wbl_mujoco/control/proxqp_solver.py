"""A dense ProxSuite problem of fixed dimensions, warm-started tick to tick.

``init`` runs once (and on a retry), ``update`` + ``solve`` every other tick, each time from the
previous solution (``WARM_START_WITH_PREVIOUS_RESULT``). A retry (``reinit=True``) starts cold
from the equality-constrained guess instead: a failed iterate is a bad starting point, and
ProxSuite keeps it across ``init``. With ``closest=True`` ProxSuite's primal-infeasibility
solving is on and the closest primal-feasible point (least constraint violation) is accepted.
"""

from __future__ import annotations

import logging

import numpy as np
import proxsuite

_PQP = proxsuite.proxqp
SIMD_BUILD = not proxsuite.proxqp.__name__.startswith("proxsuite.proxsuite_pywrap.")
"""True when proxsuite was imported before wbl_mujoco and runs its AVX build (results then
depend on memory alignment, see ``wbl_mujoco/__init__.py``)."""
if SIMD_BUILD:
    logging.getLogger(__name__).warning(
        "proxsuite was imported before wbl_mujoco: its %s build makes runs irreproducible",
        proxsuite.proxqp.__name__.split(".")[1])
_SOLVED = _PQP.QPSolverOutput.PROXQP_SOLVED
_CLOSEST = _PQP.QPSolverOutput.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE
_WARM = _PQP.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
_COLD = _PQP.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS

INF = 1e20
"""ProxSuite's "no bound"."""


class DenseProxQP:
    """min ½xᵀHx + gᵀx s.t. Ax = b, l ≤ Cx ≤ u (and l_box ≤ x ≤ u_box when ``box``).

    Args:
        n, n_eq, n_in: dimensions.
        box: use ProxSuite's native box constraints on x.
        eps_abs: absolute tolerance; max_iter, max_iter_in: outer and inner iteration caps.
    """

    def __init__(
        self, n: int, n_eq: int, n_in: int, box: bool, eps_abs: float, max_iter: int,
        max_iter_in: int,
    ) -> None:
        self.box = box
        self.qp = _PQP.dense.QP(n, n_eq, n_in, box_constraints=box)
        settings = self.qp.settings
        settings.eps_abs = eps_abs
        settings.eps_rel = 0.0
        settings.max_iter = max_iter
        settings.max_iter_in = max_iter_in
        settings.verbose = False
        settings.initial_guess = _WARM
        self._initialised = False

    def solve(
        self, data: tuple[np.ndarray, ...], reinit: bool = False, closest: bool = False
    ) -> tuple[bool, str, int]:
        """Solve for ``data`` = (H, g, A, b, C, l, u[, l_box, u_box]).

        Returns:
            (accepted, status name, iterations); accepted means solved (or, with
            ``closest``, closest-feasible) with a finite solution in :attr:`x`.
        """
        qp = self.qp
        settings = qp.settings
        settings.primal_infeasibility_solving = closest
        settings.initial_guess = _COLD if reinit else _WARM
        args = data if self.box else data[:7]
        if reinit or not self._initialised:
            qp.init(*args)
            self._initialised = True
        else:
            qp.update(*args)
        qp.solve()
        settings.initial_guess = _WARM
        info = qp.results.info
        accepted = (_SOLVED, _CLOSEST) if closest else (_SOLVED,)
        ok = info.status in accepted and bool(np.all(np.isfinite(qp.results.x)))
        return ok, str(info.status).rsplit(".", 1)[-1], int(info.iter)

    @property
    def x(self) -> np.ndarray:
        """The last solution (a copy)."""
        return np.array(self.qp.results.x)

    def __repr__(self) -> str:
        return f"DenseProxQP(n={self.qp.model.dim}, box={self.box})"
