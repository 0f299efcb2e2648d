"""The sagittal CoM plan: modes composed step by step, switches by Definition 1.

For footholds x_k [m] and keyframe values (v_k [m/s], l_k [m]) the CoM x(t) is built forward
in time from rest: a launch (SLM law) onto step 0's curve (``launch_lead`` short of its apex,
where the rear foot lifts), then per step the mode's phase
curve until it meets the next step's entry curve (a PIPM hyperbola at its keyframe apex, or the
stop branch of an SLM), and a final stop. A plan whose step 0 is an SLM starts in its hold
instead (at rest at its rest position: a stand of ``initial_hold_s``, the hold, the relaunch
to step 1). A plan that ends in a stop (``Layout.end_in_stop``: a swing follows it) has no
relaunch from its last step, an SLM: it stops and holds as any stop, and the final stop is
then ``end_hold_s`` more at rest at that stop's rest position. The steps are walking steps
(PIPM, MMCM, SLM): a swing (PM) is planned around, between walks (:mod:`.walks`).
"""

from __future__ import annotations

from dataclasses import dataclass

from wbl_mujoco.phase_space.errors import PlanError
from wbl_mujoco.phase_space.mmcm import MMCM
from wbl_mujoco.phase_space.mode import POLY, LocomotionMode, Piece
from wbl_mujoco.phase_space.pipm import PIPM
from wbl_mujoco.phase_space.plan import Segment
from wbl_mujoco.phase_space.slm import SLM
from wbl_mujoco.phase_space.switch import contact_switch
from wbl_mujoco.spec.vocabulary import Mode


@dataclass
class Layout:
    """Per-step geometry and targets the sagittal plan needs (index k = step, K = final)."""

    modes: list[Mode]  # p_k
    X: list[float]  # stance foothold x of step k, X[K] = last landing [m]
    v: list[float]  # keyframe apex velocity [m/s]
    hold_s: dict[int, float]  # SLM steps: time at rest [s]
    x_rest0: float  # CoM x at t = 0 [m]
    v_nominal: float
    l_nominal: float
    end_in_stop: bool = False  # the last step is a stop the plan ends in (no relaunch)


@dataclass
class StepTimes:
    t_in: float = 0.0
    t_curve: float = 0.0  # start of the step's own phase curve (after the launch for k = 0)
    t_out: float = 0.0
    rest: float | None = None  # SLM: CoM at rest
    launch: float | None = None  # SLM: launch starts


@dataclass
class Sagittal:
    pieces: list[Piece]
    segments: list[Segment]
    times: list[StepTimes]
    knots: list[tuple[float, bool]]  # (x [m], blend allowed)
    t_launch: tuple[float, float]  # launch start/end [s] (a first SLM step: its relaunch)
    t_final_rest: float
    t_end: float
    x_final_rest: float
    mmcm: dict[int, tuple[float, float, float, float]]  # k: (x_in, xd_in, x_out, xd_out)


def _entry_velocity(lay: Layout, j: int) -> float:
    """Apex velocity [m/s] of the curve step j is entered on: its keyframe's."""
    return lay.v[j]


def _stop_decel(lay: Layout, j: int, rest: float, p, before: LocomotionMode | None) -> float:
    """Stop deceleration [m/s^2] of an SLM entered from step j-1: ``stop_decel``, raised when
    needed so that the stop branch xd^2 = 2 a (rest - x) starts above the previous step's apex
    (then the two curves cross between its foot and the rest position), and so that step
    j-1's swing lasts at least ``stop_entry_swing_s`` (at most ``stop_decel_max``).

    ``before`` is step j-1's pendulum from the start of its curve (its swing foot lifts
    ``double_support_s`` later): the stop branch through its state (x, xd) at T = that lift
    plus ``stop_entry_swing_s`` has a = xd^2 / (2 (rest - x)). Step 0's curve starts at its
    apex, so a step 0 into a stop had the shortest swings: 0.14 s for 0.63 m in a random_50
    draw (the foot landed 0.14 m short), 0.23 s for 0.87 m in another (it fell)."""
    x_b, v2 = lay.X[j - 1], lay.v[j - 1] ** 2
    d = rest - x_b
    if d <= 0:
        return p.stop_decel
    a = max(p.stop_decel, 1.5 * v2 / (2.0 * d))
    if before is not None and p.stop_entry_swing_s > 0.0:
        s = before.state(p.double_support_s + p.stop_entry_swing_s)
        if s.x < rest:
            a = max(a, min(s.xd * s.xd / (2.0 * (rest - s.x)), p.stop_decel_max))
    return a


def _hyperbola(lay: Layout, j: int, omega: float) -> PIPM:
    m = PIPM(lay.X[j], omega)
    m.set_initial_state(lay.X[j], _entry_velocity(lay, j))
    return m


def _launch_target(lay: Layout, p, omega: float) -> tuple[float, float]:
    """The state (x [m], xdot [m/s]) the launch from rest ends in: on step 0's pendulum curve
    (its keyframe apex over the foothold), ``launch_lead`` behind the foothold, at most half
    the launch's travel."""
    x = lay.X[0] - max(min(p.launch_lead, 0.5 * (lay.X[0] - lay.x_rest0)), 0.0)
    return x, _hyperbola(lay, 0, omega).phase_velocity_sq(x) ** 0.5


def build_sagittal(lay: Layout, p, omega: list[float], omega_final: float) -> Sagittal:
    """x(t) of the whole plan for per-step omegas [rad/s] (``p``: PlannerParams)."""
    K = len(lay.modes)
    final_rest = lay.X[K] + (p.slm_rest_offset if p.final_rest_offset is None
                             else p.final_rest_offset)

    def entry(j: int, before: LocomotionMode | None = None) -> tuple[LocomotionMode, float]:
        """Entry curve of step j (j == K: the final stop) and the bracket end [m]; ``before``:
        see :func:`_stop_decel`."""
        if j == K:
            m = SLM()
            m.set_parameters(final_rest, _stop_decel(lay, j, final_rest, p, before), 0.0,
                             (final_rest, 0.0))
            return m, final_rest
        if lay.modes[j] is Mode.SLM:
            m = SLM()
            rest = lay.X[j] + p.slm_rest_offset
            decel = _stop_decel(lay, j, rest, p, before) if j > 0 else p.stop_decel
            # the last stop of a plan that ends in it: no launch (exit at rest)
            out = (rest, 0.0) if j == K - 1 and lay.end_in_stop else \
                (lay.X[j + 1], _entry_velocity(lay, j + 1))
            m.set_parameters(rest, decel, lay.hold_s[j], out)
            return m, rest
        return _hyperbola(lay, j, omega[j]), lay.X[j]

    pieces: list[Piece] = []
    segments: list[Segment] = []
    times = [StepTimes() for _ in range(K)]
    knots: list[tuple[float, bool]] = [(lay.x_rest0, True)]
    mmcm: dict[int, tuple[float, float, float, float]] = {}

    def add(k: int, mode: LocomotionMode, t0: float, dur: float, model: Mode,
            labels: list[str] | None = None) -> None:
        ps = mode.pieces(t0, dur)
        pieces.extend(ps)
        for i, q in enumerate(ps):
            segments.append(Segment(k, q.t0, q.t1, model, labels[i] if labels else str(model)))

    if lay.modes[0] not in (Mode.PIPM, Mode.MMCM, Mode.SLM):
        raise PlanError(f"step 0: cannot start with mode {lay.modes[0]}")
    if lay.modes[0] is Mode.SLM:
        # start in the stop's hold: stand at its rest position for initial_hold_s, then the
        # SLM (entered at rest: no stop stage) holds and relaunches to step 1
        pieces.append(Piece(0.0, p.initial_hold_s, POLY, lay.x_rest0, 0.0, 0.0, 0.0))
        segments.append(Segment(0, 0.0, p.initial_hold_s, Mode.SLM, "stand"))
        t = p.initial_hold_s
        state = (lay.x_rest0, 0.0)
    else:  # launch from rest onto step 0's curve, launch_lead short of its apex
        target = _launch_target(lay, p, omega[0])
        launch = SLM()
        launch.set_parameters(lay.x_rest0, p.stop_decel, p.initial_hold_s, target)
        launch.set_initial_state(lay.x_rest0, 0.0)
        add(0, launch, 0.0, launch.total_s, Mode.SLM, ["stand", "launch"])
        t = launch.total_s
        state = target
        knots.append((target[0], True))
    t_launch = (p.initial_hold_s, t)
    entered: dict[int, tuple[LocomotionMode, float]] = {}
    for k in range(K):
        st = times[k]
        st.t_in = 0.0 if k == 0 else t
        st.t_curve = t
        pk = lay.modes[k]
        if pk in (Mode.PIPM, Mode.MMCM):
            m = MMCM() if pk is Mode.MMCM else PIPM()
            m.set_parameters(lay.X[k], omega[k])
            m.set_initial_state(*state)
            nxt, hi = entry(k + 1, m)
            entered[k + 1] = (nxt, hi)  # a stop keeps the deceleration its switch was found with
            x_out = contact_switch(m, nxt, lay.X[k], hi)
            dur = m.time_to(x_out)
            add(k, m, t, dur, pk)
            s_out = m.state(dur)
            if pk is Mode.MMCM:
                mmcm[k] = (state[0], state[1], s_out.x, s_out.xd)
            knots.append((x_out, True))
        else:  # SLM
            m, rest = entered.get(k) or entry(k)
            m.set_initial_state(*state)
            d_stop, d_hold, d_launch = m.durations()
            add(k, m, t, m.total_s, Mode.SLM,
                [lb for lb, d in (("stop", d_stop), ("hold", d_hold), ("launch", d_launch))
                 if d > 0.0])
            st.rest, st.launch = t + d_stop, t + d_stop + d_hold
            if k == 0:  # a first stop: at rest from t = 0, launched at the end of its hold
                st.rest, t_launch = 0.0, (st.launch, t + m.total_s)
            knots += [(rest, True), (lay.X[k + 1], True)]
            dur = m.total_s
            s_out = m.state(dur)
        t += dur
        st.t_out = t
        state = (s_out.x, s_out.xd)
    if lay.end_in_stop:
        # the plan ends in its last stop: at rest there since its hold, stand end_hold_s more
        rest = lay.X[K - 1] + p.slm_rest_offset
        pieces.append(Piece(t, t + p.end_hold_s, POLY, rest, 0.0, 0.0, 0.0))
        segments.append(Segment(K, t, t + p.end_hold_s, Mode.SLM, "hold"))
        knots.append((lay.X[K] + 1.0, True))
        return Sagittal(pieces, segments, times, knots, t_launch, t, t + p.end_hold_s, rest,
                        mmcm)
    # final stop
    fin, _ = entered.get(K) or entry(K)
    fin.set_initial_state(*state)
    d_stop = fin.durations()[0]
    hold = 2 * p.settle_s + p.close_s + p.end_hold_s
    fin.set_parameters(final_rest, fin.decel, hold, (final_rest, 0.0))
    fin.set_initial_state(*state)
    add(K, fin, t, d_stop + hold, Mode.SLM, ["stop", "hold"])
    knots += [(final_rest, True), (final_rest + 1.0, True)]
    return Sagittal(pieces, segments, times, knots, t_launch, t + d_stop, t + d_stop + hold,
                    final_rest, mmcm)
