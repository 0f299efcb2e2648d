"""Sagittal footholds of a step sequence, chosen together by a small linear program.

Variables x_0..x_K [m]: x_k is the stance foothold of step k, x_K the last landing. Each foot
stays on its tread (the sole ``foothold_margin`` inside its edges; a stop's closing foot may
use the whole tread, except in a plan that starts in its stop: there x_1 is where the other
foot stands at t = 0; its toe ``riser_clearance`` more behind the riser of a huge rise
ahead, when the program stays feasible with it), and each step's length x_{k+1} - x_k lies
inside the keyframe cell T^-1(q_k) (1 cm, or if infeasible 2 mm, inside its bounds; with
``soft_cells`` a length may leave its cell, at :data:`SOFT_CELL_WEIGHT` per metre). Among
those, the program minimises the weighted L1 distance to the preferred values: the keyframe
step length, then the tread centre, and a stop's ``stop_step``, and each length's shortfall
from the band :data:`CELL_MARGIN` inside its cell's bounds. A caller's preferred footholds
(``prefer``) come before all of those.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy.optimize import linprog

from wbl_mujoco.phase_space.commands import StepCommand
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.phase_space.params import PlannerParams
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.scenario import HUGE_RISE, Tread


def plan_footholds(commands: Sequence[StepCommand], treads: Sequence[Tread],
                   grid: KeyframeGrid, p: PlannerParams,
                   pinned: Mapping[int, float] | None = None,
                   prefer: Mapping[int, float] | None = None,
                   soft_cells: bool = False) -> list[float]:
    """x_0..x_K [m] (see the module docstring). Raises PlanError when no footholds exist.

    The step lengths are kept 1 cm inside their cells when that is feasible, 2 mm otherwise.
    ``pinned`` fixes x_j [m] for the given j (a replan keeps the footholds already planted);
    ``prefer`` pulls x_j toward a value [m] with the largest weight (:data:`PREFER_WEIGHT`),
    clamped to x_j's tread (the walk to a gap's edge before a swing). ``soft_cells``: the
    step lengths' cells become costs instead of bounds (a replan whose planted footholds leave
    no lengths inside their cells: the steps then leave them by as little as the treads allow,
    and the relation monitor sees it, instead of a plan that moves a planted foot).
    """
    insets = (0.002,) if soft_cells else (0.01, 0.002)  # soft: always feasible, keep it tight
    for risers in (True, False):
        for inset in insets:
            try:
                return _solve(commands, treads, grid, p, inset, pinned or {}, prefer or {},
                              risers, soft_cells)
            except PlanError as err:
                last = err
    raise last


SOFT_CELL_WEIGHT = 1000.0
"""LP weight [1/m] of a step length outside its keyframe cell with ``soft_cells`` (above every
other term: a length leaves its cell only where the treads and the pins leave no other way)."""


CELL_MARGIN = 0.03
"""Distance [m] a step length keeps from its keyframe cell's bounds where the treads allow it
(the cells are 0.1 m wide). The measured length is the distance between the measured soles,
and landings miss their footholds by 1-2 cm: at the bare inset (1 cm) ``random_50`` draws 0 and
9 measured 0.550 m and 0.645 m for their cells' 0.55 and 0.65 bounds, planned at 0.56 and 0.66
m. Without this band the tread-centre terms, summed over the footholds after a step, pull the
chain back at the cost of one step's length, to its bound (a stop's closing 0.11 m of [0.10,
0.20], the steps after it 0.56 m of [0.55, 0.65])."""

MARGIN_WEIGHT = 6.0
"""LP weight [1/m] of a step length's shortfall from the :data:`CELL_MARGIN` band: more than
the tread centres of a horizon's footholds (0.5 each); with a step's keyframe-length term (3)
less than a caller's preferred foothold (the walk to a gap's edge keeps its front foot there:
at 8 the last step before each swing of ``paper_fig6`` moved 2 cm back and the second swing
measured 0.663 m for its cell's [0.55, 0.65])."""

PREFER_WEIGHT = 10.0
"""LP weight of a caller's preferred foothold (the others are 0.5 to 4, MMCM lengths 12)."""

MMCM_LENGTH_WEIGHT = 12.0
"""LP weight of an MMCM step's length deviation from its keyframe (3 for the others): the arm's
contact force is bounded, so the other steps take a shift first. Measured on paper_fig7: the
walk to the first gap's edge stretched steps 7-9 to 0.74 m (cell [0.65, 0.75]) and the huge
drop's MMCM step 8 then needed 5.1 m/s^2, outside the friction cones (a PlanError)."""


def _front_room(treads: Sequence[Tread], t: int, p: PlannerParams, risers: bool) -> float:
    """Extra room [m] a sole on tread t keeps from its front edge: the riser clearance when the
    next tread is a huge rise (a moderate riser the swing's lift-off clears, see
    :func:`~.swing.horizontal_start`)."""
    if not risers or t + 1 >= len(treads) or treads[t + 1].crack:
        return 0.0
    return p.riser_clearance if treads[t + 1].height >= treads[t].height + HUGE_RISE else 0.0


def _solve(commands: Sequence[StepCommand], treads: Sequence[Tread], grid: KeyframeGrid,
           p: PlannerParams, inset: float, pinned: Mapping[int, float],
           prefer: Mapping[int, float], risers: bool, soft_cells: bool = False) -> list[float]:
    K = len(commands)
    n = K + 1
    bounds: list[tuple[float, float]] = []
    c0 = treads[commands[0].from_tread]
    m = p.foot_half_length + p.foothold_margin
    first_stop = commands[0].p is Mode.SLM
    # room behind the first stance foot for the other foot at the start (>= 0.15 m); a plan
    # that starts in a stop has that foot closed ahead instead (x_1)
    room = 0.0 if first_stop else min(p.initial_rear_gap, 0.15)
    bounds.append((c0.x_start + m + room,
                   c0.x_end - m - _front_room(treads, commands[0].from_tread, p, risers)))
    rows, lo, hi = [], [], []
    terms: list[tuple[dict[int, float], float, float]] = [
        ({0: 1.0}, c0.x_center + p.initial_stance_offset, 1.0)]
    for c in commands:
        k = c.k
        to = treads[c.to_tread]
        # a stop's closing foot may use the whole tread, unless the plan starts closed (the
        # foot stands there from t = 0, landed by a swing)
        margin = 0.0 if c.p is Mode.SLM and k > 0 else p.foothold_margin
        mm = p.foot_half_length + margin
        bounds.append((to.x_start + mm,
                       to.x_end - mm - _front_room(treads, c.to_tread, p, risers)))
        cell = grid.cell(c.q)
        rows.append((k, k + 1))
        lo.append(cell.l_lo + inset)
        hi.append(cell.l_hi - inset)
        if c.p is Mode.SLM:
            terms.append(({k + 1: 1.0, k: -1.0}, p.stop_step, 2.0))
        else:  # the keyframe's step length first, the tread centre second
            w = MMCM_LENGTH_WEIGHT if c.p is Mode.MMCM else 3.0
            terms += [({k + 1: 1.0, k: -1.0}, grid.value(c.q)[1], w),
                      ({k + 1: 1.0}, to.x_center, 0.5)]
    for j, x in prefer.items():
        if 0 <= j < n:
            terms.append(({j: 1.0}, min(max(x, bounds[j][0]), bounds[j][1]), PREFER_WEIGHT))
    for j, x in pinned.items():
        if 0 <= j < n:
            bounds[j] = (x, x)
    nt = len(terms)
    ns = len(rows) if soft_cells else 0
    nm = len(rows)
    # variables: x (n), e (nt) >= |a.x - t|, with soft cells s (ns) >= each length's excess,
    # b (nm) >= each length's shortfall from the CELL_MARGIN band
    nv = n + nt + ns + nm
    a_ub, b_ub = [], []
    for j, (coef, target, _) in enumerate(terms):
        for sgn in (1.0, -1.0):
            row = np.zeros(nv)
            for i, v in coef.items():
                row[i] = sgn * v
            row[n + j] = -1.0
            a_ub.append(row)
            b_ub.append(sgn * target)
    for s, ((i, j), l_lo, l_hi) in enumerate(zip(rows, lo, hi, strict=True)):
        for sgn, bound in ((1.0, l_hi), (-1.0, -l_lo)):  # lo - s <= x_j - x_i <= hi + s
            row = np.zeros(nv)
            row[j], row[i] = sgn, -sgn
            if soft_cells:
                row[n + nt + s] = -1.0
            a_ub.append(row)
            b_ub.append(bound)
            # lo + M - b <= x_j - x_i <= hi - M + b (M from the cell's own bound, not the inset)
            row = np.zeros(nv)
            row[j], row[i] = sgn, -sgn
            row[n + nt + ns + s] = -1.0
            a_ub.append(row)
            b_ub.append(bound + inset - CELL_MARGIN)
    cost = np.r_[np.zeros(n), [w for _, _, w in terms], np.full(ns, SOFT_CELL_WEIGHT),
                 np.full(nm, MARGIN_WEIGHT)]
    res = linprog(cost, A_ub=np.array(a_ub), b_ub=np.array(b_ub),
                  bounds=bounds + [(0.0, None)] * (nt + ns + nm), method="highs")
    if res.status != 0:
        bad = [b for b in bounds if b[0] > b[1]]
        why = "a tread is shorter than a foot" if bad else (
            "no footholds keep every sole on its tread and every step length in its keyframe "
            "cell (e.g. two stops in a row on short treads)")
        raise PlanError(f"footholds: {why}")
    return [float(x) for x in res.x[:n]]
