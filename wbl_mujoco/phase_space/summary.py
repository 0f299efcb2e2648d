"""What a plan does per step, measured on its own pieces (apex velocity, step length), and the
MMCM contact forces at sample instants."""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from wbl_mujoco.phase_space.mmcm import MMCM
from wbl_mujoco.phase_space.mode import Piece, eval_piece
from wbl_mujoco.phase_space.plan import Plan, PlannedStep
from wbl_mujoco.spec.vocabulary import Mode


def _x_time(plan_x: list[Piece], t0: float, t1: float, x: float) -> float:
    starts = [q.t0 for q in plan_x]

    def f(t: float) -> float:
        i = max(0, min(len(starts) - 1, sum(1 for s in starts if s <= t) - 1))
        return eval_piece(plan_x[i], t)[0] - x

    if f(t0) > 0.0 or f(t1) < 0.0:
        return t0 if abs(f(t0)) < abs(f(t1)) else t1
    return float(brentq(f, t0, t1, xtol=1e-12))


def summaries(commands, lay, sag, P) -> list[PlannedStep]:
    out = []
    pieces = sag.pieces

    def xd_at(t: float) -> float:
        q = max((q for q in pieces if q.t0 <= t), key=lambda q: q.t0)
        return eval_piece(q, t)[1]

    for k, cmd in enumerate(commands):
        st = sag.times[k]
        if cmd.p is Mode.SLM:
            apex, length = 0.0, P[k + 1][0] - P[k][0]
        else:
            apex = xd_at(_x_time(pieces, st.t_curve, st.t_out, lay.X[k]))
            length = P[k + 1][0] - P[k][0]
        out.append(PlannedStep(cmd, st.t_in, st.t_out, 1 if k % 2 == 0 else 0, P[k], P[k + 1],
                               apex, length))
    return out


def mmcm_forces(plan: Plan, st, foot, hand, a_z: float, p, t_release: float | None = None
                ) -> list[tuple]:
    """Contact forces of an MMCM step at 5 instants of its hand contact (the step's curve,
    up to ``t_release`` [s] when the hand leaves before the switch); PlanError if outside the
    cones."""
    m = MMCM()
    m.set_vertical_acceleration(a_z)
    rows = []
    foot = np.asarray(foot, dtype=float)
    for i in range(5):
        t_end = st.t_out if t_release is None else t_release
        t = st.t_curve + (t_end - st.t_curve) * (1e-3 + 0.998 * i / 4.0)
        com, _, acc = plan.com(t)
        cop = foot.copy()  # the foot's force acts at the rolled CoP (PlannerParams.cop_roll)
        cop[0] += p.cop_roll * (com[0] - foot[0])
        m.set_contacts(cop, hand, p.mass, p.mu)
        rows.append((t, m.contact_forces(com, acc[0], acc[1])))
    return rows
