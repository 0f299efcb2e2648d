"""Lateral CoM, feet, hands and the contact schedule of a plan (after :mod:`.sagittal`).

Lateral y (world frame [m]): single-foot phases follow the lateral PIPM about the stance
foot; double-support phases (launch, SLM, final stop) are cubic Hermite pieces (a stop:
:func:`_stop_lateral`). After each single-foot phase the next lateral foothold comes from the
Newton-Raphson search :func:`~.switch.lateral_foot_placement`: from the lateral state at the
sagittal switch, the CoM on the new foot turns (lateral keyframe, ydot = 0) at the middle of
its single support, shifted by at most a quarter of it to steer the lateral switch position
back to the walking line y = 0. The lateral switch is then simultaneous with the sagittal
one and the sway stays bounded. A plan that starts in a stop (step 0 SLM) stands with the
first stance foot at y = -hip_width/2, the CoM at rest ``stop_inside`` inside it and the
other foot already closed at its lateral foothold. A plan that ends in a stop
(``Layout.end_in_stop``) closes that stop's free foot ``hip_width`` beside its stance foot and
shifts the CoM from over the stance foot to the middle of the feet after its hold (no final
closing swing). Hands reach the side rail in MMCM steps and
ride with the CoM otherwise.
"""

from __future__ import annotations

import math

from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.hands import hand_timelines
from wbl_mujoco.phase_space.mode import POLY, Piece, eval_piece
from wbl_mujoco.phase_space.pipm import PIPM
from wbl_mujoco.phase_space.plan import ContactInterval, Plan, Timeline
from wbl_mujoco.phase_space.summary import mmcm_forces, summaries
from wbl_mujoco.phase_space.swing import Swing, horizontal_start
from wbl_mujoco.phase_space.switch import lateral_foot_placement
from wbl_mujoco.spec.vocabulary import Mode, SysAction


def stance_foot(k: int) -> int:
    """Stance foot of step k: 1 (right) for even k, 0 (left) for odd k."""
    return 1 if k % 2 == 0 else 0


MAX_ENTRY_FOOT = 0.25
"""Bound [m] on |y| of the foothold of a step entered from double support (the first step, a
relaunch); the plans of the scenarios put it at 0.21 m at most, a fast step into the final
stop right after a launch at 0.33 m (see :func:`build_limbs`, ``entry``)."""


BRACE_RELEASE = 0.75
"""A huge drop's brace (``*_af``) holds the rail for at most this fraction of its MMCM step's
curve (and at most :data:`BRACE_HOLD_S`), then the stance foot carries the rest alone (the
MMCM law is the pendulum over that foot, the hand only shares the load). Its point lies just
ahead of the stance foot on that foot's rail (:data:`BRACE_OFFSETS`): by the end of the step
the CoM has passed it, and a hand held to the switch folds the arm onto the rail (measured:
elbow at -2.59 of -2.6 rad, the forearm on the rail 0.03 s before the switch)."""

BRACE_HOLD_S = 0.5
"""Longest brace [s] from the start of a huge drop's curve. Released at a fixed share of the
curve, no share served both huge drops measured (2-4 perturbed starts each):

- paper_fig6 step 6 (keyframe 0.4 m/s, a 1.0 s curve): released at 0.75 the hand's departure
  (0.4 s) runs into the step's last part, where the stance heel lifts and the swing foot
  reaches 0.15 m down. The departure then carries the largest QP cost (1e4-5e4), the CoM task
  misses its acceleration by 4-9 m/s², and the pelvis rolls at up to 1.2 rad/s at the
  touchdown; that roll becomes 0.12 m/s of lateral CoM velocity on landing, the CoM crosses the
  new stance foot's outer edge and an arm hits the rail in step 7. Lateral CoM error 0.2 s into
  the stop that follows: 0.16-0.18 m at 0.75, 0.13 m at 0.6 (an arm on the rail in step 6 or
  7), 0.04-0.05 m at 0.5, 0.02 m at 0.4.
- tests/gate/huge_drop.toml (keyframe 0.6 m/s, a 0.8 s curve): at 0.4 or 0.5 the free left
  forearm comes down on the upper tread's rail at the end of the step (1.78-1.86 s; 0 of 4
  starts pass at 0.4, 0 of 2 at 0.5); at 0.6 (2 of 2) and 0.75 the gate passes.

Both are served by the same hold, about 0.5 s (fig6: 0.5 of its curve; the gate: 0.63)."""

BRACE_OFFSETS = (0.05, 0.2, 0.35)
"""Brace points tried for ``*_af`` [m], ahead of the stance foothold, in this order. The
nearest first: at the step's start the CoM is about 0.3 m behind the foothold, and a point
0.35 m ahead (on the lower tread's rail) lay out of reach: the torso pitched 25 deg forward
and the hand slid off the rail."""

PUSH_OFFSETS = (-0.15, 0.0, 0.15)
"""Push points tried for ``*_ah`` (a huge rise) [m], in this order, relative to the stance
foothold. The push lasts the whole step; within a walk the step starts 0.3 m behind the
foothold and switches 0.3 m past it. About the middle in every step, paper_fig6's pushes move
by up to 5 cm and it fails at step 4 from 3 of 4 perturbed starts (a forearm on a rail post
after the first swing; 0 of 4 before). A plan's first step: :data:`FIRST_PUSH_OFFSETS`."""


FIRST_PUSH_OFFSETS = (0.0, -0.15, 0.15)
"""Push points tried for ``*_ah`` in a plan's first step [m], in this order, relative to the
middle of the CoM's travel over the foothold: that step starts where the launch ends, at most
``launch_lead`` behind the foothold, so its travel is only the 0.3 m ahead. Pushing 0.15 m
behind the foothold (stairs_huge), the arm ended behind the body at its shoulder pitch and
roll limits and 55-80 QPs came out primal infeasible; 0.15 m behind the middle (the
foothold) the arm still stood at both limits through the push, the hand stayed at x = 0 while
the CoM moved 0.25 m on, the CoM missed its forward acceleration by 3-4 m/s^2 and the robot fell
in step 1 (a forearm on the rail). From the middle (with the hand's hop over the rails,
:data:`~.hands.HAND_CLEARANCE`) it walks steps 0-6."""


def _side(foot: int) -> float:
    return 1.0 if foot == 0 else -1.0


def hermite(t0: float, t1: float, y0: float, v0: float, y1: float, v1: float) -> Piece:
    """Cubic from (y0, v0) at t0 to (y1, v1) at t1 as a POLY piece."""
    T = t1 - t0
    if T <= 0.0:
        return Piece(t0, t0, POLY, y1, v1, 0.0, 0.0)
    b = (3.0 * (y1 - y0) - (2.0 * v0 + v1) * T) / (T * T)
    d = (2.0 * (y0 - y1) + (v0 + v1) * T) / (T**3)
    return Piece(t0, t1, POLY, y0, v0, b, d)


def _stop_lateral(p, t_in: float, y0: float, yd0: float, t_rest: float, t_end: float,
                  over: float, mid: float | None) -> list[Piece]:
    """Lateral y [m] of a stop over [t_in, t_end] [s]: to rest at ``over`` at t_rest, held; the
    final stop then shifts to ``mid`` over ``stop_shift_s``, a stop inside the walk (``mid``
    None) stays over its stance foot for its relaunch (see :data:`PlannerParams.stop_shift_s`)."""
    hold = [hermite(t_in, t_rest, y0, yd0, over, 0.0)]
    if mid is None:
        return hold + [hermite(t_rest, t_end, over, 0.0, over, 0.0)]
    t_s0 = min(t_rest + 2.0 * p.settle_s + p.close_s, t_end)
    t_shift = min(t_s0 + p.stop_shift_s, t_s0 + 0.8 * (t_end - t_s0))
    return hold + [hermite(t_rest, t_s0, over, 0.0, over, 0.0),
                   hermite(t_s0, t_shift, over, 0.0, mid, 0.0),
                   hermite(t_shift, t_end, mid, 0.0, mid, 0.0)]


def turn_offset(p, grid_nominal: tuple[float, float]) -> tuple[float, float]:
    """(c [m], lateral speed at a switch [m/s]) of a periodic nominal walk with the feet at
    +/- hip_width/2: the CoM turns c inside the foot at the apex, c cosh(w tau) = w/2 at the
    switch tau after it."""
    v, l = grid_nominal
    w = math.sqrt(p.g / p.com_height)
    tau = math.asinh(0.5 * l * w / v) / w
    c = p.turn_offset if p.turn_offset is not None else 0.5 * p.hip_width / math.cosh(w * tau)
    return c, w * c * math.sinh(w * tau)


def build_limbs(commands, treads, p, lay, Zt, feet0, sag, path, zp, vert, omega) -> Plan:
    K = len(commands)
    hw = 0.5 * p.hip_width
    c, v_lat = turn_offset(p, (lay.v_nominal, lay.l_nominal))
    entry_hyp = [m in (Mode.PIPM, Mode.MMCM) for m in lay.modes] + [False]

    def single(j: int) -> tuple[float, float]:
        """Single-support interval of step j on its stance foot [s]."""
        st = sag.times[j]
        return st.t_curve, st.t_out

    def entry(j: int) -> tuple[float, float]:
        """(foothold y [m], lateral entry speed [m/s]) of a step j entered from double support
        at (0, side * v): the lateral CoM turns at the middle of its single support T,
        y_f = (v/w) coth(w T / 2). v is the switch speed v_lat unless that puts the foot beyond
        :data:`MAX_ENTRY_FOOT` (a short single support, e.g. a step into the final stop right
        after a launch): then v = MAX_ENTRY_FOOT w tanh(w T / 2), the foot at that bound."""
        t0, t1 = single(j)
        w = omega[j]
        wt = w * math.tanh(0.5 * w * (t1 - t0))
        v = v_lat if v_lat / wt <= MAX_ENTRY_FOOT else MAX_ENTRY_FOOT * wt
        return _side(stance_foot(j)) * v / wt, _side(stance_foot(j)) * v

    def chain_foot(j: int) -> float:
        return entry(j)[0]

    Y = [0.0] * (K + 1)
    first_stop = lay.modes[0] is Mode.SLM
    if first_stop:
        # the plan starts in a stop's hold: the first stance foot on its side of the walking
        # line, the CoM at rest stop_inside inside it (the zero-length seed: y = that, ydot = 0)
        Y[0] = _side(stance_foot(0)) * hw
        y_rest = Y[0] - _side(stance_foot(0)) * p.stop_inside
        yp: list[Piece] = [hermite(0.0, 0.0, y_rest, 0.0, y_rest, 0.0)]
    else:
        Y[0] = chain_foot(0)
        yp = [hermite(0.0, sag.t_launch[1], 0.0, 0.0, 0.0, entry(0)[1])]
    lat_sw: list[tuple[int, float, float, float]] = []

    def y_state(t: float) -> tuple[float, float]:
        y, yd, _ = eval_piece(yp[-1], t)
        return y, yd

    def place(k: int, mode, t0: float, t_sw: float) -> None:
        """Lateral foothold of step k+1 from the lateral trajectory ``mode`` (started at t0):
        the Newton-Raphson search makes the CoM turn at the middle of its single support."""
        nf = stance_foot(k + 1)
        Y[k + 1] = _side(nf) * hw
        if not entry_hyp[k + 1]:
            return
        y_s, yd_s = mode.state(t_sw - t0)
        s0, s1 = single(k + 1)
        # turn at the middle of the single support, shifted to steer the lateral switch
        # position (the walking line) half-way back to y = 0 per step: turning at
        # (1 + kappa) T/2 moves the exit by about side * d w T tanh(w T / 2) kappa
        wT = omega[k + 1] * (s1 - s0)
        kappa = -0.5 * _side(nf) * y_s / (hw * wT * math.tanh(0.5 * wT))
        t_turn = 0.5 * (s1 - s0) * (1.0 + min(max(kappa, -0.25), 0.25))
        y = lateral_foot_placement(y_s, yd_s, omega[k + 1], t_turn, Y[k + 1])
        if _side(nf) * (y - y_s) < 0.02:
            raise PlanError(f"step {k + 1}: lateral foothold {y:.3f} m is not outside the CoM "
                            f"at {y_s:.3f} m")
        Y[k + 1] = y
        lat_sw.append((k, t_sw, y, t_sw + t_turn))

    for k in range(K):
        st = sag.times[k]
        s = stance_foot(k)
        y0, yd0 = y_state(st.t_curve)
        if lay.modes[k] in (Mode.PIPM, Mode.MMCM):
            m = PIPM(Y[k], omega[k])
            m.set_initial_state(y0, yd0)
            yp += m.pieces(st.t_curve, st.t_out - st.t_curve)
            place(k, m, st.t_curve, st.t_out)
        elif k == K - 1 and lay.end_in_stop:
            # the stop the plan ends in: its free foot closes hip_width beside the stance foot
            # (no step follows to place it for), the CoM stays over the stance foot
            Y[K] = Y[k] - _side(s) * p.hip_width
            over = Y[k] - _side(s) * p.stop_inside
            yp += _stop_lateral(p, st.t_in, y0, yd0, st.rest, st.t_out, over, None)
        else:
            Y[k + 1] = chain_foot(k + 1)
            over = Y[k] - _side(s) * p.stop_inside
            yp += _stop_lateral(p, st.t_in, y0, yd0, st.rest, st.launch, over, None)
            yp.append(hermite(st.launch, st.t_out, over, 0.0, 0.0, entry(k + 1)[1]))
    sK = stance_foot(K)
    y_close = Y[K] - _side(sK) * p.hip_width
    if lay.end_in_stop:
        # the plan ends in its last stop's closed stance: the CoM shifts from over the stance
        # foot to the middle of the feet (as in a final stop) and stands there
        t0 = sag.times[-1].t_out
        over, mid = y_state(t0)[0], 0.5 * (Y[K - 1] + Y[K])
        t_shift = min(t0 + p.stop_shift_s, t0 + 0.8 * (sag.t_end - t0))
        yp += [hermite(t0, t_shift, over, 0.0, mid, 0.0),
               hermite(t_shift, sag.t_end, mid, 0.0, mid, 0.0)]
    else:
        # final stop on the last foothold, the other foot closes beside it
        y0, yd0 = y_state(sag.times[-1].t_out)
        yp += _stop_lateral(p, sag.times[-1].t_out, y0, yd0, sag.t_final_rest, sag.t_end,
                            Y[K] - _side(sK) * p.stop_inside, 0.5 * (Y[K] + y_close))
    yp = [q for q in yp if q.t1 > q.t0] or yp[:1]

    # ---- feet ---------------------------------------------------------------------
    P = [(lay.X[j], Y[j], Zt[j]) for j in range(K + 1)]
    # at t = 0 the other (left) foot stands behind the first stance foot, or, in a plan that
    # starts in a stop, where the stop closed it (x_1: its landing, already there)
    pos = {1: P[0], 0: P[1] if first_stop else (feet0[0], hw, Zt[0])}
    since = {0: 0.0, 1: 0.0}
    fpieces: dict[int, list[tuple]] = {0: [], 1: []}
    contacts: list[ContactInterval] = []

    def peak(p0, p1) -> float:
        lo, hi = min(p0[0], p1[0]) - p.foot_half_length, max(p0[0], p1[0]) + p.foot_half_length
        hs = [tr.height for tr in treads if not tr.crack and tr.x_end > lo and tr.x_start < hi]
        return max(hs + [p0[2], p1[2]]) + p.swing_clearance

    def stance_until(f: int, t: float) -> None:
        fpieces[f].append(("fix", since[f], t, pos[f], True))
        contacts.append(ContactInterval(("left_foot", "right_foot")[f], since[f], t, pos[f]))

    edges = [(tr.x_start, tr.height) for tr in treads if not tr.crack]

    def swing(f: int, lift: float, land: float, target) -> None:
        stance_until(f, lift)
        start = pos[f]
        z_peak = peak(start, target)
        h0 = horizontal_start(start, target, z_peak, edges, p.foot_half_length)
        fpieces[f].append(("swing", lift, land, Swing(lift, land, start, target, z_peak, h0)))
        pos[f], since[f] = target, land

    for k in range(K):
        st, s = sag.times[k], stance_foot(k)
        o = 1 - s
        if lay.modes[k] is Mode.SLM and k == 0:
            continue  # a first stop: its free foot is closed from t = 0
        if lay.modes[k] is Mode.SLM:
            lift = st.rest + p.settle_s
            swing(o, lift, lift + p.close_s, P[k + 1])
        else:
            swing(o, st.t_curve + p.double_support_s, st.t_out, P[k + 1])
    if not lay.end_in_stop:  # (a plan that ends in a stop has its feet closed already)
        o = 1 - sK
        lift = sag.t_final_rest + p.settle_s
        swing(o, lift, lift + p.close_s, (lay.X[K], y_close, Zt[K]))
    for f in (0, 1):
        stance_until(f, sag.t_end)
    feet = [Timeline(fpieces[0]), Timeline(fpieces[1])]

    # ---- hands --------------------------------------------------------------------
    events: list[tuple[int, float, float, tuple[float, float, float], float]] = []
    forces: dict[int, list[tuple]] = {}
    idle = Timeline([("free", 0.0, math.inf, (0.0, 0.0, 0.0))])
    draft = Plan(steps=[], segments=sag.segments, x_pieces=sag.pieces, y_pieces=yp,
                 z_pieces=zp, path=path, feet=feet, hands=[idle, idle], contacts=[],
                 t_end=sag.t_end)
    free_at = [-math.inf, -math.inf]  # a hand never in contact is free from the start

    def pick(pref: int, t_c: float) -> int:
        return pref if free_at[pref] <= t_c - 2 * p.reach_s else 1 - pref

    for k, cmd in enumerate(commands):
        st = sag.times[k]
        if cmd.p is Mode.MMCM:
            first = pick(stance_foot(k), st.t_curve)
            push = cmd.s is SysAction.LH_AH
            offsets = PUSH_OFFSETS if push else BRACE_OFFSETS
            base = lay.X[k]
            if push and k == 0:  # a first step starts where the launch ends
                base = 0.5 * (sag.mmcm[k][0] + sag.mmcm[k][2])
                offsets = FIRST_PUSH_OFFSETS
            t_rel = st.t_out
            if cmd.s is SysAction.LH_AF:
                t_rel = st.t_curve + min(BRACE_HOLD_S, BRACE_RELEASE * (st.t_out - st.t_curve))
            best: tuple | PlanError | None = None
            for h, dx in [(h, dx) for h in (first, 1 - first) for dx in offsets]:
                xh = base + dx
                # on a rail segment: over a tread with a surface, clear of its ends
                under = [tr for tr in treads if not tr.crack
                         and tr.x_start + 0.05 <= xh <= tr.x_end - 0.05]
                if not under:
                    continue
                pt = (xh, _side(h) * p.rail_y, under[0].height + p.rail_height)
                try:
                    rows = mmcm_forces(draft, st, P[k], pt, vert[k][2], p, t_rel)
                except PlanError as exc:
                    best = best or exc
                    continue
                best = (h, pt, rows)
                break
            if not isinstance(best, tuple):
                raise PlanError(f"step {k} (MMCM): {best or 'no side-rail point within reach'}")
            h, pt, rows = best
            forces[k] = [(t, h, f) for t, f in rows]
            events.append((h, st.t_curve, t_rel, pt, p.reach_s))
            free_at[h] = t_rel

    def rail_top(x0: float, x1: float) -> float:
        lo, hi = min(x0, x1), max(x0, x1)
        return max((tr.height + p.rail_height for tr in treads
                    if not tr.crack and tr.x_start <= hi and tr.x_end >= lo), default=-math.inf)

    hands, hand_contacts = hand_timelines(events, sag.t_end, rail_top)
    contacts += hand_contacts

    steps = summaries(commands, lay, sag, P)
    plan = Plan(steps=steps, segments=sag.segments, x_pieces=sag.pieces, y_pieces=yp,
                z_pieces=zp, path=path, feet=feet, hands=hands, contacts=contacts,
                t_end=sag.t_end,
                extras={"omega": list(omega),
                        "omega_sagittal": [w * p.sagittal_rate for w in omega],
                        "turn_offset": c, "lateral_switches": lat_sw,
                        "vertical": vert})
    plan.extras["mmcm_forces"] = forces
    return plan
