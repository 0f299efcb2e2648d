"""Plan a walk: step commands + treads -> a :class:`~.plan.Plan`.

The commands are walking steps (PIPM, MMCM, SLM) from rest to rest. A swing (PM) is no step
of such a plan: a sequence with swings is planned as the walks between them
(:func:`~.walks.plan_walks`), the swing itself is run by its mode controller.

1. Footholds (:mod:`.footholds`): step k's stance foot stands on ``from_tread`` at x_k; its
   swing foot lands at x_{k+1} on ``to_tread`` (the same tread for a stop), every step length
   inside its keyframe cell, every sole on its tread.
2. Sagittal x(t) (:mod:`.sagittal`) and the CoM height (:mod:`.path`): the CoM surface of each
   step is the line through the heights of the foothold chain (x_j, z_j + com_height) at its
   switch positions; omega_k = sqrt(g / z_apex) follows from that line, so the two are solved
   by a fixed-point iteration (a few passes). MMCM steps replace the line by a constant
   vertical acceleration a_z in time, C1 with the lines before and after.
3. Lateral y(t), feet, hands and the contact schedule (:mod:`.limbs`).

A plan starts at rest in double support. Before a first PIPM or MMCM step the first stance
foot (right) stands at x_0 and the other ``initial_rear_gap`` behind it; the CoM launches to
step 0's keyframe apex. A first SLM step (a stop right after a swing, :mod:`.walks`) starts
in that stop's hold: the stance foot at x_0, the other foot closed at x_1, the CoM at rest at
x_0 + ``slm_rest_offset`` over the stance foot; it stands ``initial_hold_s`` plus the stop's
hold, then relaunches to step 1 as after a stop inside a walk. A plan ends at rest in double
support: a final stop on x_K (the other foot closes beside it), or, with ``end_in_stop`` (a
stop right before a swing), in the last stop's hold, its free foot closed at x_K ahead of the
stance foot, then ``end_hold_s`` at rest there (no relaunch, no second closing swing).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from wbl_mujoco.phase_space.commands import StepCommand
from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.footholds import plan_footholds
from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.phase_space.limbs import build_limbs
from wbl_mujoco.phase_space.mode import POLY, Piece
from wbl_mujoco.phase_space.params import PlannerParams
from wbl_mujoco.phase_space.path import HeightPath
from wbl_mujoco.phase_space.pipm import hyperbolic_time_to
from wbl_mujoco.phase_space.plan import PATH, Plan
from wbl_mujoco.phase_space.sagittal import Layout, Sagittal, build_sagittal
from wbl_mujoco.spec.vocabulary import Mode
from wbl_mujoco.world.scenario import Tread


def safe_x(tread: Tread, x: float, p: PlannerParams) -> float:
    """x [m] clamped so that the sole stays ``foothold_margin`` inside the tread."""
    lo = tread.x_start + p.foot_half_length + p.foothold_margin
    hi = tread.x_end - p.foot_half_length - p.foothold_margin
    return tread.x_center if lo > hi else min(max(x, lo), hi)


def _check(commands: Sequence[StepCommand], treads: Sequence[Tread],
           end_in_stop: bool = False) -> None:
    if not commands:
        raise PlanError("no steps to plan")
    for i, c in enumerate(commands):
        if c.k != i:
            raise PlanError(f"step commands must be numbered 0..K-1; position {i} has k={c.k}")
        if c.p is Mode.PM:
            raise PlanError(f"step {i} is a swing (PM): plan_steps plans walks; plan the walks "
                            "around a swing with phase_space.walks.plan_walks")
        if not (0 <= c.from_tread < len(treads) and 0 <= c.to_tread < len(treads)):
            raise PlanError(f"step {i}: tread {c.from_tread} -> {c.to_tread} out of range")
        if i > 0 and c.from_tread != commands[i - 1].to_tread:
            raise PlanError(f"step {i} starts on tread {c.from_tread}, step {i - 1} ended on "
                            f"{commands[i - 1].to_tread}")
        if treads[c.to_tread].crack:
            raise PlanError(f"step {i} lands on cracked tread {c.to_tread}")
    if commands[-1].p is Mode.SLM and not end_in_stop:
        raise PlanError(f"the last step {commands[-1].k} is a {commands[-1].p} step: a stop "
                        "needs the step after it (its relaunch)")
    if end_in_stop and commands[-1].p is not Mode.SLM:
        raise PlanError(f"end_in_stop: the last step {commands[-1].k} is a {commands[-1].p} "
                        "step, not a stop (SLM)")


def _human_tread(treads: Sequence[Tread], c: StepCommand) -> Tread | None:
    """The tread whose human stop ``c`` waits for: the first uncracked tread ahead of its own
    (beyond the gap for a stop right before a swing)."""
    return next((tr for tr in treads[c.to_tread + 1:] if not tr.crack), None)


def _layout(commands: Sequence[StepCommand], treads: Sequence[Tread], grid: KeyframeGrid,
            p: PlannerParams, waits: Mapping[int, float] | None = None,
            pinned: Mapping[int, float] | None = None,
            prefer: Mapping[int, float] | None = None, end_in_stop: bool = False,
            soft_cells: bool = False) -> tuple[Layout, list[float], tuple[float, float]]:
    c0 = commands[0].from_tread
    X = plan_footholds(commands, treads, grid, p, pinned, prefer, soft_cells)
    x0 = X[0]
    Zt = [treads[c0].height] + [treads[c.to_tread].height for c in commands]
    v: list[float] = []
    hold: dict[int, float] = {}
    for c in commands:
        v.append(grid.value(c.q)[0])
        if c.p is Mode.SLM:
            if waits is not None and c.k in waits:
                wait = waits[c.k]
            else:
                nxt = _human_tread(treads, c)
                wait = (nxt.human_s or 0.0) if nxt is not None else 0.0
            hold[c.k] = 2 * p.settle_s + p.close_s + wait + p.human_margin_s
    if commands[0].p is Mode.SLM:
        # the plan starts in the stop's hold: the other foot closed at x_1, the CoM at rest at
        # the stop's rest position
        rear, x_rest0 = X[1], x0 + p.slm_rest_offset
    else:
        rear = safe_x(treads[c0], x0 - p.initial_rear_gap, p)
        x_rest0 = x0 - p.launch_fraction * (x0 - rear)
    lay = Layout([c.p for c in commands], X, v, hold, x_rest0,
                 *map(float, grid.value(grid.nominal)), end_in_stop=end_in_stop)
    return lay, Zt, (rear, x0)


def _height(sag: Sagittal, lay: Layout, Zt: list[float], p: PlannerParams
            ) -> tuple[HeightPath, list[Piece], dict[int, tuple[float, float, float]]]:
    """The CoM height path, the z pieces in time and per MMCM step (z_in, zd_in, a_z)."""
    xs: list[float] = []
    for x, _ in sag.knots:
        if not xs or x > xs[-1] + 1e-6:
            xs.append(x)
    chain = np.asarray(Zt, dtype=float) + p.com_height
    for k, mode in enumerate(lay.modes):  # huge drops: the CoM higher over the upper foot
        if mode is Mode.MMCM and k + 1 < len(Zt) and Zt[k + 1] < Zt[k]:
            lift = p.drop_com_lift
            if k > 0:  # no steeper than drop_lift_slope from the foothold before
                lift = min(lift, p.drop_lift_slope * (lay.X[k] - lay.X[k - 1]))
            chain[k] += lift
    zs = list(np.interp(xs, lay.X, chain))
    ws = [p.blend_halfwidth] * len(xs)
    vert: dict[int, tuple[float, float, float]] = {}
    last_exit: tuple[int, float] | None = None  # (step, zd at exit) of the previous MMCM
    for k in sorted(sag.mmcm):
        x_in, xd_in, x_out, xd_out = sag.mmcm[k]
        ia = int(np.argmin(np.abs(np.asarray(xs) - x_in)))
        ib = int(np.argmin(np.abs(np.asarray(xs) - x_out)))
        T = sag.times[k].t_out - sag.times[k].t_curve
        if last_exit is not None and last_exit[0] == k - 1:
            zd_a = last_exit[1]
        else:
            zd_a = (zs[ia] - zs[ia - 1]) / (xs[ia] - xs[ia - 1]) * xd_in if ia > 0 else 0.0
        # constant a_z, C1 at entry; exit height Z_b chosen so that the exit vertical velocity
        # continues along the line to the next knot (x_n, z_n):
        #   Z_b - T^2/2 a_z = Z_a + zd_a T,   T a_z + r Z_b = r z_n - zd_a,  r = xd_out/(x_n - x_b)
        r = xd_out / (xs[ib + 1] - xs[ib])
        det = -0.5 * T * T * r - T
        rhs1, rhs2 = zs[ia] + zd_a * T, r * zs[ib + 1] - zd_a
        a_z = (rhs1 * r - rhs2) / det
        zs[ib] = rhs1 + 0.5 * T * T * a_z
        zd_b = zd_a + a_z * T
        vert[k] = (zs[ia], zd_a, a_z)
        ws[ia] = ws[ib] = 0.0
        last_exit = (k, zd_b)
    path = HeightPath(xs, zs, ws)
    zp: list[Piece] = []
    for seg in sag.segments:
        if seg.model is Mode.MMCM:
            z0, zd0, a_z = vert[seg.k]
            zp.append(Piece(seg.t0, seg.t1, POLY, z0, zd0, 0.5 * a_z, 0.0))
        elif not zp or zp[-1].kind != PATH:
            zp.append(Piece(seg.t0, seg.t1, PATH, 0.0, 0.0, 0.0, 0.0))
    return path, zp, vert


def plan_steps(commands: Sequence[StepCommand], treads: Sequence[Tread],
               grid: KeyframeGrid | None = None, params: PlannerParams | None = None,
               waits: Mapping[int, float] | None = None,
               pinned: Mapping[int, float] | None = None,
               prefer: Mapping[int, float] | None = None, *,
               end_in_stop: bool = False, soft_cells: bool = False) -> Plan:
    """Plan the walking steps ``commands`` over ``treads`` (see the module docstring); a PM
    command is a PlanError (plan the walks around a swing with :func:`~.walks.plan_walks`).

    ``waits`` maps an SLM step k to the time [s] it waits at rest for the way to clear (beyond
    the settle and closing phases); without an entry the wait is the announced ``human_s`` of
    the tread ahead (a plan made in advance). The closed loop passes its own: the stop ends when
    the sensor sees the tread clear, not at a time written in the scenario. ``pinned`` fixes
    sagittal footholds x_j [m] (stance foothold of step j): a replan keeps the planted ones;
    ``prefer`` pulls footholds toward given x_j [m]; ``soft_cells`` lets step lengths leave
    their keyframe cells where the pins leave no other way (see :func:`plan_footholds`).

    ``end_in_stop``: the last step is a stop (SLM) that a swing follows (a human beyond the
    gap, :func:`~.walks.plan_walk`): the plan ends in that stop's hold, at rest over its stance
    foot x_{K-1} with the other foot closed at x_K, and then stands ``end_hold_s`` in that
    stance (no relaunch, no final closing swing). Without it a last SLM step is a PlanError.
    """
    grid = grid or KeyframeGrid()
    p = params or PlannerParams()
    _check(commands, treads, end_in_stop)
    lay, Zt, feet0 = _layout(commands, treads, grid, p, waits, pinned, prefer, end_in_stop,
                             soft_cells)
    K = len(commands)
    w0 = math.sqrt(p.g / p.com_height)
    roll = p.sagittal_rate

    def sagittal(omega: list[float]):
        return build_sagittal(lay, p, [w * roll for w in omega], w0)

    omega = [w0] * K
    for _ in range(20):
        sag = sagittal(omega)
        path, zp, vert = _height(sag, lay, Zt, p)
        new = list(omega)
        for k in range(K):
            if lay.modes[k] is Mode.SLM:
                continue
            z_apex = path.eval(lay.X[k])[0] - Zt[k]
            if lay.modes[k] is Mode.MMCM:
                x_in, xd_in = sag.mmcm[k][0], sag.mmcm[k][1]
                tau = hyperbolic_time_to(x_in, xd_in, lay.X[k], omega[k] * roll, lay.X[k])
                z0, zd0, a_z = vert[k]
                z_apex = z0 + zd0 * tau + 0.5 * a_z * tau * tau - Zt[k]
                new[k] = math.sqrt((p.g + a_z) / z_apex)
            else:
                new[k] = math.sqrt(p.g / z_apex)
        change = max(abs(a - b) for a, b in zip(new, omega, strict=True))
        omega = new
        if change < 1e-9:
            break
    else:
        raise PlanError("CoM surface and omegas did not converge")
    sag = sagittal(omega)
    path, zp, vert = _height(sag, lay, Zt, p)
    return build_limbs(commands, treads, p, lay, Zt, feet0, sag, path, zp, vert, omega)
