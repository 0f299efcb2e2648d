"""The outcome of one whole-body QP solve (a frozen record crossing to the controller and logs)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class QPResult:
    """One solve of the whole-body QP.

    Attributes:
        tau: (nj,) joint torques [N m] (JOINT_NAMES order), before clipping to ctrlrange.
        dv: (nv,) Pinocchio accelerations of the solution (zeros on a fallback).
        forces: contact name -> its force vector [N] (world axes; a foot: 4 corners x 3).
        ok: True when ProxSuite solved the (unrelaxed) problem.
        status: ProxSuite status name of the last attempt.
        iterations: ProxSuite iterations of the last attempt.
        build_s: time to assemble the matrices [s].
        solve_s: time in ProxSuite (update + solve, retries included) [s].
        fallback: None, or what was used instead of a solution ("relaxed (...)", "previous
            torques").
    """

    tau: np.ndarray
    dv: np.ndarray
    forces: dict[str, np.ndarray]
    ok: bool
    status: str
    iterations: int
    build_s: float
    solve_s: float
    fallback: str | None
