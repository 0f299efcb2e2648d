"""Whole plans: keyframe cells, energies, the stop, MMCM cones, lateral timing, continuity,
feet and contacts, measured independently on the sampled references; a swing (PM) is no step
of a plan (the walks around it are planned by ``walks.plan_walks``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from phase_fixtures import STOP, E, cmd, cracked, flat, make_treads, mixed
from scipy.optimize import brentq

from wbl_mujoco.phase_space import (
    KeyframeGrid,
    PlanError,
    PlannerParams,
    StepCommand,
    limbs,
    plan_steps,
)
from wbl_mujoco.phase_space.hands import HAND_CLEARANCE, HAND_OFFSET, hand_timelines
from wbl_mujoco.phase_space.mode import HYP, eval_piece
from wbl_mujoco.phase_space.walks import plan_walks
from wbl_mujoco.spec.vocabulary import Keyframe, Mode, SysAction

GRID = KeyframeGrid()


@pytest.fixture(scope="module")
def plan():
    treads, commands = mixed()
    return plan_steps(commands, treads, GRID)


@pytest.fixture(scope="module")
def treads():
    return mixed()[0]


def _time_at_x(plan, t0: float, t1: float, x: float) -> float:
    return brentq(lambda t: plan.com(t)[0][0] - x, t0, t1, xtol=1e-12)


def _foot_contacts(plan):
    return [c for c in plan.contact_schedule if c.limb.endswith("foot")]


def test_every_planned_step_lies_in_its_keyframe_cell(plan) -> None:
    assert {s.command.p for s in plan.steps} == {Mode.PIPM, Mode.MMCM, Mode.SLM}
    feet = _foot_contacts(plan)
    for st in plan.steps:
        c = st.command
        cell = GRID.cell(c.q)
        # measured on the references: apex where the CoM passes the foot
        if c.p is Mode.SLM:
            ts = np.linspace(st.t_start, st.t_end, 400)
            apex = min(abs(plan.com(t)[1][0]) for t in ts)
        else:
            t_a = _time_at_x(plan, st.t_start, st.t_end, st.foothold[0])
            apex = plan.com(t_a)[1][0]
        # step length: from the contact schedule (landing - stance)
        landing = [f for f in feet if abs(f.t0 - st.t_end) < 1e-9 or (
            c.p is Mode.SLM and st.t_start < f.t0 < st.t_end)]
        length = landing[0].position[0] - st.foothold[0]
        assert apex == pytest.approx(st.apex_velocity, abs=1e-6)
        assert length == pytest.approx(st.step_length, abs=1e-6)
        assert cell.contains(apex, length), (c, apex, length, cell)


def test_pipm_orbital_energy_is_conserved_along_each_step(plan) -> None:
    checked = 0
    assert plan.extras["omega_sagittal"] == plan.extras["omega"]  # cop_roll 0: the paper's
    for st, w in zip(plan.steps, plan.extras["omega"], strict=True):
        if st.command.p is not Mode.PIPM:
            continue
        segs = [s for s in plan.segments if s.k == st.command.k and s.model is Mode.PIPM]
        for seg in segs:
            energies = []
            for t in np.linspace(seg.t0, seg.t1, 40)[1:-1]:
                (x, _, z), (xd, _, _), (xdd, _, _) = plan.com(t)
                energies.append(0.5 * xd * xd - 0.5 * w * w * (x - st.foothold[0]) ** 2)
                assert xdd == pytest.approx(w * w * (x - st.foothold[0]), abs=1e-9)
            assert np.ptp(energies) < 1e-10
            checked += 1
        # omega comes from the step's CoM line: g / w^2 is its height over the foot
        z_line = plan.path.eval(st.foothold[0])[0]
        assert 9.81 / w**2 == pytest.approx(z_line - st.foothold[2], abs=1e-9)
        assert 0.8 < z_line - st.foothold[2] < 0.97
    assert checked >= 8


def test_a_rolling_cop_keeps_the_keyframes_and_lowers_the_switch_accelerations() -> None:
    """cop_roll alpha: the sagittal law's implied CoP x - xdd / omega^2 (omega from the CoM
    height, as the lateral plan's) lies at x_f + alpha (x - x_f), on the heel side while the
    CoM is behind the foot and on the toe side ahead of it; the apexes stay in their cells,
    the lateral plan keeps omega, and the largest sagittal acceleration of a walk falls."""
    treads, commands = mixed()
    alpha = 0.25
    base = plan_steps(commands, treads, GRID)
    rolled = plan_steps(commands, treads, GRID, PlannerParams(cop_roll=alpha))
    feet = _foot_contacts(rolled)
    checked = 0
    for st, w, ws in zip(rolled.steps, rolled.extras["omega"], rolled.extras["omega_sagittal"],
                         strict=True):
        assert ws == pytest.approx(w * math.sqrt(1.0 - alpha), rel=1e-12)
        c = st.command
        if c.p is not Mode.PIPM:
            continue
        xf = st.foothold[0]
        for seg in [s for s in rolled.segments if s.k == c.k and s.model is Mode.PIPM]:
            for t in np.linspace(seg.t0, seg.t1, 30)[1:-1]:
                (x, _, _), _, (xdd, _, _) = rolled.com(t)
                assert x - xdd / w**2 == pytest.approx(xf + alpha * (x - xf), abs=1e-9)
                checked += 1
        t_a = _time_at_x(rolled, st.t_start, st.t_end, xf)
        apex = rolled.com(t_a)[1][0]
        landing = [f for f in feet if abs(f.t0 - st.t_end) < 1e-9]
        assert GRID.cell(c.q).contains(apex, landing[0].position[0] - xf)
    assert checked > 100

    def peak(p, t0: float, t1: float) -> float:
        return max(abs(p.com(t)[2][0]) for t in np.linspace(t0, t1, 2000))

    # the walking steps of each plan (after the launch, before the final stop)
    walk = [(p.steps[1].t_start, p.steps[-2].t_end) for p in (base, rolled)]
    assert peak(rolled, *walk[1]) < 0.85 * peak(base, *walk[0])
    with pytest.raises(ValueError, match="cop_roll"):
        PlannerParams(cop_roll=1.0)


def test_pipm_com_moves_on_a_line_between_blends(plan) -> None:
    st = plan.steps[5]
    seg = next(s for s in plan.segments if s.k == 5)
    ts = np.linspace(seg.t0, seg.t1, 9)[2:-2]
    pts = np.array([plan.com(t)[0] for t in ts])
    slope = np.polyfit(pts[:, 0], pts[:, 2], 1)
    resid = pts[:, 2] - np.polyval(slope, pts[:, 0])
    assert np.max(np.abs(resid)) < 1e-9 and st.command.p is Mode.PIPM


def test_plan_steps_rejects_a_swing_with_one_clear_line() -> None:
    """A PM step is no step of a walk: plan_steps names it and the way to plan around it."""
    treads, commands = cracked()
    with pytest.raises(PlanError) as exc:
        plan_steps(commands, treads, GRID)
    assert str(exc.value) == ("step 1 is a swing (PM): plan_steps plans walks; plan the walks "
                              "around a swing with phase_space.walks.plan_walks")
    # also as the last step (before: "needs the step after it"), and whatever comes before
    with pytest.raises(PlanError, match=r"^step 1 is a swing \(PM\): plan_steps plans walks"):
        plan_steps(commands[:2], treads, GRID)
    # the remedy it names plans the walks on either side of the gap, without a PM step
    walks = plan_walks(commands, treads, GRID)
    assert [(w.k0, w.k1, w.swing_after) for w, _ in walks] == [(0, 1, True), (2, 3, False)]
    assert all(s.command.p is Mode.PIPM for _, p in walks for s in p.steps)


def test_slm_comes_to_rest_waits_and_launches(plan, treads) -> None:
    st = next(s for s in plan.steps if s.command.p is Mode.SLM)
    k = st.command.k
    ts = np.linspace(st.t_start, st.t_end, 2000)
    speeds = np.array([plan.com(t)[1][0] for t in ts])
    at_rest = ts[np.abs(speeds) < 1e-12]
    human = treads[st.command.to_tread + 1].human_s
    assert at_rest.size and at_rest[-1] - at_rest[0] >= human
    assert np.all(speeds >= -1e-12)
    assert speeds[0] > 0.3  # arrives moving
    nxt = plan.steps[k + 1]
    v_next = GRID.value(nxt.command.q)[0]
    assert plan.com(st.t_end)[1][0] == pytest.approx(v_next, abs=1e-9)
    assert plan.com(st.t_end)[0][0] == pytest.approx(nxt.foothold[0], abs=1e-9)
    # waiting for the human: both feet down on the same tread, the stop's step apart
    for t in np.linspace(at_rest[-1] - human, at_rest[-1], 10):
        r = plan.sample(t)
        assert r.contacts[:2] == (True, True)
        assert r.foot_pos[0][2] == pytest.approx(r.foot_pos[1][2])
        assert abs(r.foot_pos[0][0] - r.foot_pos[1][0]) == pytest.approx(st.step_length)


def _starts_in_a_stop():
    """A stop as the first step (a human on tread 1), an MMCM relaunch up a huge rise, a walk."""
    treads = make_treads([(0.0, 0.6, False, None), (0.15, 0.6, False, 1.5),
                          (0.0, 0.6, False, None), (0.0, 0.6, False, None)])
    commands = [cmd(0, E.HA, STOP, 0, 0), cmd(1, E.HU, Keyframe(0, 1), 0, 1),
                cmd(2, E.MU, Keyframe(1, 1), 1, 2), cmd(3, E.MU, Keyframe(1, 1), 2, 3)]
    return treads, commands


def test_plan_steps_can_start_in_a_stop_and_relaunch_from_it() -> None:
    treads, commands = _starts_in_a_stop()
    p = plan_steps(commands, treads, GRID)
    par = PlannerParams()
    st, nxt = p.steps[0], p.steps[1]
    assert nxt.command.p is Mode.MMCM
    r0 = p.initial_state
    assert r0.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
    assert r0.contacts == (True, True, False, False)
    assert r0.foot_pos[1] == pytest.approx(st.foothold) and r0.foot_pos[0] == pytest.approx(
        st.landing)
    assert r0.com_pos[0] == pytest.approx(st.foothold[0] + par.slm_rest_offset)
    assert r0.com_pos[2] == pytest.approx(par.com_height)
    # at rest for the stand, the settle and closing terms, the human's time and the margin
    launch = next(s for s in p.segments if s.k == 0 and s.label == "launch")
    assert launch.t0 == pytest.approx(par.initial_hold_s + 2 * par.settle_s + par.close_s
                                      + treads[1].human_s + par.human_margin_s, abs=1e-12)
    ts = np.linspace(0.0, st.t_end, 1500)
    speeds = np.array([p.com(t)[1][0] for t in ts])
    assert np.all(np.abs(speeds[ts < launch.t0]) < 1e-12) and np.all(speeds >= -1e-12)
    # no foot moves before the relaunch's step; step 1 starts on the closed foot
    assert all(c.t0 == 0.0 and c.t1 > st.t_end for c in _foot_contacts(p) if c.t0 == 0.0)
    assert nxt.foothold == pytest.approx(st.landing)
    c, cv, _ = p.com(st.t_end)
    assert (c[0], cv[0]) == pytest.approx((nxt.foothold[0], GRID.value(nxt.command.q)[0]),
                                          abs=1e-9)
    # every step inside its cell (the stop: apex 0 at rest, step length the closed foot's)
    for s in p.steps:
        assert GRID.cell(s.command.q).contains(s.apex_velocity, s.step_length)
    assert st.step_length == pytest.approx(r0.foot_pos[0][0] - r0.foot_pos[1][0])
    assert min(abs(v) for v in speeds) == st.apex_velocity == 0.0
    # continuous, and the lateral sway and feet as bounded as a walk's
    for t in _boundaries(p):
        a, b = p.sample(t - 1e-9), p.sample(t + 1e-9)
        assert np.max(np.abs(a.com_pos - b.com_pos)) < 1e-6, t
        assert np.max(np.abs(a.com_vel - b.com_vel)) < 1e-5, t
        assert np.max(np.abs(a.foot_pos - b.foot_pos)) < 1e-6, t
    ys = np.array([p.com(t)[0][1] for t in np.linspace(0, p.t_end, 2000)])
    feet = np.array([s.foothold[1] for s in p.steps])
    assert np.max(np.abs(ys)) < 0.2 and np.max(np.abs(feet)) < 0.3
    assert np.all(np.abs(np.diff(feet)) > 0.1)
    # a stop alone still needs its relaunch
    with pytest.raises(PlanError, match="needs the step after it"):
        plan_steps(commands[:1], treads, GRID)


def test_mmcm_contact_forces_lie_inside_their_cones(plan) -> None:
    mmcm = [s for s in plan.steps if s.command.p is Mode.MMCM]
    assert {s.command.s for s in mmcm} == {SysAction.LH_AH, SysAction.LH_AF}
    mu = 0.8 / math.sqrt(2.0)
    for st in mmcm:
        rows = plan.extras["mmcm_forces"][st.command.k]
        assert len(rows) == 5
        for t, hand, f in rows:
            com, _, acc = plan.com(t)
            assert f.margin > 1.0
            total = f.foot + f.hand
            assert total[0] == pytest.approx(60.0 * acc[0], abs=1e-6)
            assert total[2] == pytest.approx(60.0 * (9.81 + acc[2]), abs=1e-6)
            for fc in (f.foot, f.hand):
                assert abs(fc[0]) < mu * fc[2] and abs(fc[1]) < mu * fc[2]
            assert plan.sample(t).contacts[2 + hand]
        # constant vertical CoM acceleration over the step
        z_acc = [plan.com(t)[2][2] for t in np.linspace(st.t_start, st.t_end, 9)[1:-1]]
        assert np.ptp(z_acc) < 1e-9


def test_a_huge_drops_brace_lets_go_after_its_hold(plan) -> None:
    """The fore hand of a huge drop (lh_af) braces from the start of the step's curve for
    BRACE_HOLD_S, or BRACE_RELEASE of the curve when that is shorter, then stands free."""
    drops = [s for s in plan.steps if s.command.s is SysAction.LH_AF]
    assert drops
    for st in drops:
        hands = [c for c in plan.contact_schedule
                 if c.limb.endswith("_hand") and c.t0 == pytest.approx(st.t_start)]
        assert len(hands) == 1, hands
        curve = st.t_end - st.t_start
        hold = min(limbs.BRACE_HOLD_S, limbs.BRACE_RELEASE * curve)
        assert hands[0].t1 - hands[0].t0 == pytest.approx(hold)
        assert not any(plan.sample(hands[0].t1 + 1e-6).contacts[2:])


def _energy(p) -> float:
    return 0.5 * p.w**2 * (p.B**2 - p.A**2)


def test_lateral_and_sagittal_switch_times_agree(plan) -> None:
    ys = plan.y_pieces
    switches = plan.extras["lateral_switches"]
    assert len(switches) >= 8
    for _, t_sw, y_f, t_turn_planned in switches:
        old = next(p for p in ys if p.t1 == pytest.approx(t_sw))  # PIPM or MMCM law
        new = next(p for p in ys if p.t0 == pytest.approx(t_sw) and p.kind == HYP)
        assert new.c == pytest.approx(y_f)

        def g(t, old=old, new=new):  # old curve meets the new curve (Definition 1 in y)
            y, yd, _ = eval_piece(old, t)
            return yd * yd - (2 * _energy(new) + new.w**2 * (y - new.c) ** 2)

        t_lat = brentq(g, t_sw - 0.2, t_sw + 0.05, xtol=1e-12)
        assert abs(t_lat - t_sw) < 1e-3
        # the lateral CoM turns when planned, within the middle half of the single support
        end = next(s for s in plan.steps if s.t_start == pytest.approx(t_sw))
        t_turn = brentq(lambda t, new=new: eval_piece(new, t)[1], new.t0, new.t1)
        assert t_turn == pytest.approx(t_turn_planned, abs=1e-9)
        assert abs(t_turn - 0.5 * (t_sw + end.t_end)) <= 0.125 * (end.t_end - t_sw) + 1e-9


def _boundaries(plan) -> list[float]:
    ts = {s.t0 for s in plan.segments} | {p.t0 for p in plan.y_pieces}
    return sorted(t for t in ts if 1e-6 < t < plan.t_end - 1e-6)


def test_plan_is_continuous_in_com_position_and_velocity_at_every_switch(plan) -> None:
    bounds = _boundaries(plan)
    assert len(bounds) >= 20  # 13 walking steps (the swing's grasp and release are gone)
    for t in bounds:
        a, b = plan.sample(t - 1e-9), plan.sample(t + 1e-9)
        assert np.max(np.abs(a.com_pos - b.com_pos)) < 1e-6, t
        assert np.max(np.abs(a.com_vel - b.com_vel)) < 1e-5, t
        assert np.max(np.abs(a.foot_pos - b.foot_pos)) < 1e-6, t


def test_stance_feet_stay_put_and_swings_clear_the_treads(plan, treads) -> None:
    for c in _foot_contacts(plan):
        i = ("left_foot", "right_foot").index(c.limb)
        for j, t in enumerate(np.linspace(c.t0, c.t1, 7)):
            r = plan.sample(t)
            assert r.foot_pos[i] == pytest.approx(c.position, abs=1e-9)
            assert r.contacts[i] or j == 6  # contact on [t0, t1)
        assert not any(tr.crack and tr.x_start <= c.position[0] <= tr.x_end for tr in treads)
    half = 0.11
    for t in np.linspace(0.0, plan.t_end, 6000):
        r = plan.sample(t)
        for i in (0, 1):
            if r.contacts[i]:
                continue
            x, _, z = r.foot_pos[i]
            below = [tr.height for tr in treads if not tr.crack
                     and tr.x_start < x + half and tr.x_end > x - half]
            assert z >= max(below, default=-1.0) - 1e-9, (t, i, x, z)


def test_sampled_references_and_intervals(plan) -> None:
    iv = plan.step_intervals
    assert iv.shape == (len(plan.steps), 2) and iv[0, 0] == 0.0
    assert np.all(iv[1:, 0] == iv[:-1, 1]) and np.all(iv[:, 1] > iv[:, 0])
    r0 = plan.initial_state
    assert r0.com_vel == pytest.approx([0, 0, 0]) and r0.contacts == (True, True, False, False)
    assert r0.com_pos[2] == pytest.approx(0.88)
    for st in plan.steps:
        r = plan.sample(0.5 * (st.t_start + st.t_end))
        assert r.k == st.command.k and r.mode is st.command.p
        assert r.foot_pos.shape == (2, 3) and r.hand_pos.shape == (2, 3)
    end = plan.sample(plan.t_end)
    assert end.k == len(plan.steps) and end.mode is Mode.SLM
    assert end.com_vel == pytest.approx([0, 0, 0], abs=1e-12)
    assert end.contacts[:2] == (True, True)


def test_lateral_sway_stays_bounded(plan) -> None:
    ys = np.array([plan.com(t)[0][1] for t in np.linspace(0, plan.t_end, 3000)])
    feet = np.array([s.foothold[1] for s in plan.steps])
    assert np.max(np.abs(ys)) < 0.2 and np.max(np.abs(feet)) < 0.3
    assert np.all(np.abs(np.diff(feet)) > 0.1)  # the feet never cross or touch laterally


def test_flat_walk_is_periodic() -> None:
    treads, commands = flat(8)
    p = plan_steps(commands, treads, GRID)
    ys = [s.foothold[1] for s in p.steps[1:-1]]
    assert np.allclose(np.abs(ys), 0.1, atol=2e-3)
    assert np.allclose(np.diff([s.t_end - s.t_start for s in p.steps[1:-1]]), 0, atol=1e-9)


def test_bad_commands_raise_one_clear_error(treads) -> None:
    with pytest.raises(PlanError, match=r"step 0 \(e=mu, q=q0_1, s=ln_af, p=PM\): a mu step "
                                        r"cannot be planned in mode PM"):
        StepCommand(0, E.MU, Keyframe(0, 1), SysAction.LN_AF, Mode.PM, 0, 1)
    # S1 (the arm on a huge rise) is the spec monitor's to judge, not the planner's
    StepCommand(0, E.HU, Keyframe(0, 1), SysAction.LH_AN, Mode.PIPM, 0, 1)
    with pytest.raises(PlanError, match="a ha step spans 0 tread"):
        cmd(0, E.HA, STOP, 0, 1)
    tr = make_treads([(0.0, 0.6, False, None), (0.0, 0.6, True, None),
                      (0.0, 0.6, False, None)])
    with pytest.raises(PlanError, match="step 0 lands on cracked tread 1"):
        plan_steps([cmd(0, E.MU, Keyframe(1, 1), 0, 1)], tr, GRID)
    with pytest.raises(PlanError, match="step 1 starts on tread 2, step 0 ended on 1"):
        plan_steps([cmd(0, E.MU, Keyframe(1, 1), 0, 1), cmd(1, E.MU, Keyframe(1, 1), 2, 3)],
                   make_treads([(0.0, 0.6, False, None)] * 4), GRID)


def test_paper_fig6_scenario_plans_inside_every_cell() -> None:
    from wbl_mujoco.phase_space import commands_from_steps
    from wbl_mujoco.world.parse import load_scenario
    from wbl_mujoco.world.steps import intended_steps

    root = Path(__file__).resolve().parents[1]
    sc = load_scenario(root / "scenarios" / "paper_fig6.toml")
    commands = commands_from_steps(intended_steps(sc, GRID))
    walks = plan_walks(commands, sc.treads, GRID)
    assert len(walks) == 1 + sum(c.p is Mode.PM for c in commands) == 3
    modes = {s.command.p for _, p in walks for s in p.steps}
    assert modes == {Mode.PIPM, Mode.SLM, Mode.MMCM}
    for span, p in walks:
        assert len(p.steps) == span.k1 - span.k0
        for st in p.steps:
            assert st.command.q == commands[span.k0 + st.command.k].q
            assert GRID.cell(st.command.q).contains(st.apex_velocity, st.step_length)


@pytest.mark.parametrize("seed", [
    3,
    11,  # a fast first step right before a stop: its lateral foothold bounded (MAX_ENTRY_FOOT)
    29,  # a stop right after a swing: the walk after it starts in the stop's hold; the first
    # walk ends with a fast step right after a stop (bounded as seed 11's)
])
def test_random_scenarios_plan_inside_every_cell_with_bounded_sway(seed: int) -> None:
    from wbl_mujoco.phase_space import commands_from_steps
    from wbl_mujoco.world.parse import parse_scenario
    from wbl_mujoco.world.steps import intended_steps

    sc = parse_scenario(f'name = "r"\nseed = {seed}\n[random]\ntreads = 50\np_huge = 0.25\n'
                        "p_crack = 0.08\np_human = 0.08\n")
    commands = commands_from_steps(intended_steps(sc, GRID))
    walks = plan_walks(commands, sc.treads, GRID)
    assert sum(len(p.steps) for _, p in walks) + sum(s.swing_after for s, _ in walks) == len(
        commands)
    for _, p in walks:
        for st in p.steps:
            assert GRID.cell(st.command.q).contains(st.apex_velocity, st.step_length)
        feet = np.array([s.foothold[1] for s in p.steps])
        assert np.max(np.abs(feet)) < 0.3
        if len(feet) > 1:
            assert np.min(np.abs(np.diff(feet))) > 0.1
        for c in _foot_contacts(p):
            tr = next(t for t in sc.treads if t.x_start <= c.position[0] <= t.x_end)
            assert not tr.crack and c.position[2] == pytest.approx(tr.height)
            assert tr.x_start + 0.11 - 1e-9 <= c.position[0] <= tr.x_end - 0.11 + 1e-9


def _first_step_into_a_stop():
    """A 0.5 m first step onto tread 1, a stop there (a human on tread 2), a walk on."""
    treads = make_treads([(0.0, 0.6, False, None), (0.0, 0.6, False, None),
                          (0.0, 0.6, False, 1.0), (0.0, 0.6, False, None),
                          (0.0, 0.6, False, None)])
    commands = [cmd(0, E.MU, Keyframe(1, 0), 0, 1), cmd(1, E.HA, STOP, 1, 1),
                cmd(2, E.MU, Keyframe(1, 1), 1, 2), cmd(3, E.MU, Keyframe(1, 1), 2, 3)]
    return treads, commands


def test_a_first_step_into_a_stop_swings_long_enough() -> None:
    treads, commands = _first_step_into_a_stop()
    need = PlannerParams().stop_entry_swing_s
    out = {}
    # the launch ends at the apex (no launch_lead): the stop's own rule alone sets the swing
    for key, pars in (("off", PlannerParams(stop_entry_swing_s=0.0, launch_lead=0.0)),
                      ("default", PlannerParams(launch_lead=0.0)),
                      ("uncapped", PlannerParams(stop_decel_max=10.0, launch_lead=0.0))):
        p = plan_steps(commands, treads, GRID, pars)
        st = p.steps[0]
        sw = p.foot_swing(1 - st.stance, st.t_end - 1e-6)
        assert sw is not None and sw.t1 == pytest.approx(st.t_end)
        # the stop's step stays in its cell; its braking is constant up to rest
        stop = p.steps[1]
        cell = GRID.cell(stop.command.q)
        assert cell.l_lo <= stop.step_length <= cell.l_hi
        braking = []
        for t in np.linspace(stop.t_start, stop.t_end, 2000):
            _, vel, acc = p.com(t)
            if vel[0] < 1e-9:
                break
            braking.append(-acc[0])
        assert braking and max(braking) == pytest.approx(min(braking), abs=1e-6)
        out[key] = (sw.t1 - sw.t0, max(braking))
    assert out["off"][0] < 0.2 and out["off"][1] == pytest.approx(PlannerParams().stop_decel)
    # the rule asks for more braking than the cap allows here: the cap, a longer swing
    assert out["default"][1] == pytest.approx(PlannerParams().stop_decel_max)
    assert out["off"][0] + 0.05 < out["default"][0] < need
    assert out["uncapped"][0] == pytest.approx(need, abs=1e-3)


def _huge_rises_first():
    treads = make_treads([(0.0, 0.6, False, None), (0.15, 0.6, False, None),
                          (0.0, 0.6, False, None), (0.15, 0.6, False, None),
                          (0.0, 0.6, False, None), (0.0, 0.6, False, None)])
    commands = [cmd(0, E.HU, Keyframe(1, 1), 0, 1), cmd(1, E.MU, Keyframe(1, 1), 1, 2),
                cmd(2, E.HU, Keyframe(1, 1), 2, 3), cmd(3, E.MU, Keyframe(1, 1), 3, 4),
                cmd(4, E.MU, Keyframe(1, 1), 4, 5)]
    return treads, commands


@pytest.mark.parametrize("first", ["hu", "mu"])
def test_the_launch_ends_launch_lead_short_of_the_first_apex(first: str) -> None:
    """The launch from rest ends on step 0's pendulum curve ``launch_lead`` behind its
    foothold; the rear foot lifts ``double_support_s`` after that, the CoM still passes over the
    foothold at the keyframe's apex velocity, and the first swing lasts longer than with the
    launch ending at the apex (lead 0)."""
    if first == "hu":
        treads, commands = _huge_rises_first()
    else:
        treads, commands = flat(4)
    swings = {}
    for lead in (0.0, PlannerParams().launch_lead):
        par = PlannerParams(launch_lead=lead)
        p = plan_steps(commands, treads, GRID, par)
        st = p.steps[0]
        launch = next(s for s in p.segments if s.k == 0 and s.label == "launch")
        assert p.com(launch.t1)[0][0] == pytest.approx(st.foothold[0] - lead, abs=1e-9)
        sw = p.foot_swing(1 - st.stance, st.t_end - 1e-6)
        assert sw is not None
        assert sw.t0 == pytest.approx(launch.t1 + par.double_support_s, abs=1e-9)
        t_apex = _time_at_x(p, launch.t1 - 1e-9, st.t_end, st.foothold[0]) if lead else launch.t1
        assert p.com(t_apex)[1][0] == pytest.approx(GRID.value(st.command.q)[0], abs=1e-6)
        # the launch accelerates at a constant rate from rest (SLM law) up to that point
        accs = [p.com(t)[2][0] for t in np.linspace(launch.t0 + 1e-6, launch.t1 - 1e-6, 20)]
        assert max(accs) == pytest.approx(min(accs), abs=1e-9) and min(accs) > 0.0
        swings[lead] = sw.t1 - sw.t0
    assert swings[PlannerParams().launch_lead] > swings[0.0] + 0.03
    with pytest.raises(ValueError, match="launch_lead"):
        PlannerParams(launch_lead=-0.01)


def test_a_first_huge_rise_pushes_about_the_middle_of_its_com_travel() -> None:
    """A plan's first step starts where the launch ends, at most ``launch_lead`` behind its
    foothold: its hind hand pushes relative to the middle of the CoM's travel over the step
    (``limbs.FIRST_PUSH_OFFSETS``); a huge rise inside a walk pushes relative to its stance
    foothold (``limbs.PUSH_OFFSETS``)."""
    treads, commands = _huge_rises_first()
    p = plan_steps(commands, treads, GRID)
    hands = sorted((c for c in p.contact_schedule if c.limb.endswith("hand")),
                   key=lambda c: c.t0)
    assert len(hands) == 2
    first, inside = p.steps[0], p.steps[2]
    launch = next(s for s in p.segments if s.k == 0 and s.label == "launch")
    x_switch = p.com(first.t_end)[0][0]
    middle = 0.5 * (p.com(launch.t1)[0][0] + x_switch)
    assert middle - first.foothold[0] > 0.1  # the first step's CoM travels ahead of its foot
    assert hands[0].position[0] == pytest.approx(middle + limbs.FIRST_PUSH_OFFSETS[0])
    assert hands[1].position[0] == pytest.approx(inside.foothold[0] + limbs.PUSH_OFFSETS[0])
    # between its two pushes the right hand hops over the rails (tread 1's 0.15 m higher)
    assert hands[0].limb == hands[1].limb
    tops = {tr.index: tr.height + PlannerParams().rail_height for tr in treads}
    zs = []
    for t in np.linspace(hands[0].t1, hands[1].t0, 400):
        pos = p.sample(t).hand_pos[1]
        under = [tr for tr in treads if tr.x_start <= pos[0] <= tr.x_end]
        assert pos[2] >= tops[under[0].index] - 1e-9, f"below the rail top at t = {t:.3f}"
        zs.append(pos[2])
    assert max(zs) == pytest.approx(max(tops[i] for i in (0, 1, 2)) + HAND_CLEARANCE, abs=1e-3)


@pytest.mark.parametrize("gap", [0.7, 3.0])
def test_a_hand_leaves_its_rail_over_the_whole_reach_unless_its_next_push_follows(
        gap: float) -> None:
    """After a push the hand moves back to its free offset over ``reach``, also when the same
    hand pushes again seconds later (it moved back in half the time then: random_50 draw 2's
    left hand swung 0.6 m forward in 0.2 s after a hind push and met the next rail's post);
    only a next push whose reach starts within ``reach`` of the release halves it."""
    reach, t0, t1 = 0.4, 1.0, 1.5
    pt0, pt1 = (0.5, 0.4, 0.9), (2.5, 0.4, 0.9)
    events = [(0, t0, t1, pt0, reach), (0, t1 + gap, t1 + gap + 0.3, pt1, reach)]
    (left, _), _ = hand_timelines(events, 10.0)
    move = next(pc for pc in left.pieces if pc[0] == "move" and pc[1] == t1)
    assert move[3] == ("fix", pt0) and move[4] == ("free", HAND_OFFSET[0])
    assert move[2] - move[1] == pytest.approx(reach if gap > 2 * reach else 0.5 * reach)


@pytest.mark.parametrize("fixture", ["flat_stop", "mixed"])
def test_step_lengths_keep_the_cell_margin_where_the_treads_allow(fixture: str) -> None:
    """Every planned length, a stop's closing step too, lies :data:`CELL_MARGIN` inside its
    keyframe cell when the treads leave room (landings miss by 1-2 cm; the bare 1 cm inset
    let the tread-centre terms put a stop's closing step at 0.11 m of [0.10, 0.20])."""
    from wbl_mujoco.phase_space.footholds import CELL_MARGIN, plan_footholds

    if fixture == "mixed":
        treads, commands = mixed()
    else:
        treads = make_treads([(0.0, 0.6, False, None)] * 5 + [(0.0, 0.6, False, 2.0)]
                             + [(0.0, 0.6, False, None)] * 4)
        moves = [(E.MU, Keyframe(1, 1), j, j + 1) for j in range(4)] + [
            (E.HA, STOP, 4, 4)] + [(E.MU, Keyframe(1, 1), j, j + 1) for j in range(4, 9)]
        commands = [cmd(k, *m) for k, m in enumerate(moves)]
    x = plan_footholds(commands, treads, GRID, PlannerParams())
    for c, a, b in zip(commands, x, x[1:], strict=False):
        cell = GRID.cell(c.q)
        assert cell.l_lo + CELL_MARGIN - 1e-9 <= b - a <= cell.l_hi - CELL_MARGIN + 1e-9, c
