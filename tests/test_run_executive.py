"""The executive's parts without physics: perception chains, deciders, baselines."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import pytest

from wbl_mujoco.monitor.spec_monitor import SpecMonitor
from wbl_mujoco.phase_space import KeyframeGrid, PlannerParams, plan_steps
from wbl_mujoco.run.baselines import GREEDY_TABLE, nominal_world, open_loop_commands
from wbl_mujoco.run.closed_loop import make_strategy
from wbl_mujoco.run.deciders import AutomatonDecider, RuleDecider
from wbl_mujoco.run.executive import OPEN_WAIT_S, Executive
from wbl_mujoco.run.perception import KeyframeRule, sense_ahead, tread_at
from wbl_mujoco.run.trace import DiscreteStep
from wbl_mujoco.spec.vocabulary import EnvAction, Mode, SysAction
from wbl_mujoco.spec.wbl import wbl_spec
from wbl_mujoco.world.human import HumanScript
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.sensing import TerrainSensor
from wbl_mujoco.world.steps import intended_steps

ROOT = Path(__file__).resolve().parent.parent
GRID = KeyframeGrid(3)
SPEC = wbl_spec(3, "env")
SHIPPED = ["flat_walk", "stairs_moderate", "stairs_huge", "stair_crack", "human_appears",
           "paper_fig6", "paper_fig7"]


def _moves(steps) -> list[tuple[str, str, int, int]]:
    return [(s.e.value, s.q.name, s.from_tread, s.to_tread) for s in steps]


def _data(scene, humans_standing: bool) -> mujoco.MjData:
    d = mujoco.MjData(scene.model)
    scene.reset(d)
    if humans_standing:
        for h in scene.humans:
            pose = HumanScript(h).standing_pose()
            d.mocap_pos[scene.mocap_id(h)] = pose.pos
            d.mocap_quat[scene.mocap_id(h)] = pose.quat
    mujoco.mj_forward(scene.model, d)
    return d


@pytest.mark.parametrize("name", SHIPPED)
def test_sensing_ahead_sees_the_scenario(name) -> None:
    """From the start tread the chained sensor finds the scenario's moves: with the humans
    waiting aside, the terrain's (no stops); with them standing on their treads, all of them."""
    sc = load_scenario(ROOT / "scenarios" / f"{name}.toml")
    scene = build_scene(sc)
    sensor = TerrainSensor(scene.model)
    no_humans = dataclasses.replace(sc, treads=tuple(dataclasses.replace(t, human_s=None)
                                                     for t in sc.treads))
    d = _data(scene, humans_standing=False)
    got = sense_ahead(sensor, d, sc.treads, 0, KeyframeRule(GRID))
    assert _moves(got) == _moves(intended_steps(no_humans, GRID))
    d = _data(scene, humans_standing=True)
    got = sense_ahead(sensor, d, sc.treads, 0, KeyframeRule(GRID))
    assert _moves(got) == _moves(intended_steps(sc, GRID))


def test_tread_at() -> None:
    sc = load_scenario(ROOT / "scenarios" / "flat_walk.toml")
    t = sc.treads[3]
    assert tread_at(sc.treads, t.x_center) == 3
    assert tread_at(sc.treads, sc.treads[-1].x_end + 1.0) is None


def test_executive_start_predicts_the_automatons_answers() -> None:
    sc = load_scenario(ROOT / "scenarios" / "stair_crack.toml")
    scene = build_scene(sc)
    strategy = make_strategy(None, SPEC)
    ex = Executive(scene, AutomatonDecider(strategy), GRID, PlannerParams())
    cmds = ex.start(_data(scene, humans_standing=False))
    assert [c.e for c in cmds][2] is EnvAction.SC
    assert cmds[2].s is SysAction.LN_AF and cmds[2].p is Mode.PM
    assert strategy.state_index is None  # predictions run on a fork: nothing committed
    assert ex.decisions == []


def test_a_swing_onto_the_last_tread_is_kept_and_one_beyond_the_horizon_waits() -> None:
    """A swing at the end of what the sensor sees waits for the move after it, unless it
    lands on the map's last tread (then nothing comes after it: the robot lands and stands)."""
    from wbl_mujoco.world.parse import parse_scenario

    text = 'name = "end_swing"\n' + "[[tread]]\n" + "[[tread]]\nrise = 0.0\n" * 2 + (
        "[[tread]]\ncrack = true\n[[tread]]\nrise = 0.0\n")
    sc = parse_scenario(text)
    scene = build_scene(sc)
    ex = Executive(scene, AutomatonDecider(make_strategy(None, SPEC)), GRID, PlannerParams())
    cmds = ex.start(_data(scene, humans_standing=False))
    assert cmds[-1].p is Mode.PM and cmds[-1].to_tread == len(sc.treads) - 1
    # the last move the sensor sees is a swing, and the map goes on after it
    far = parse_scenario('name = "far_swing"\n' + "[[tread]]\n" + "[[tread]]\nrise = 0.0\n"
                         * 7 + "[[tread]]\ncrack = true\n" + "[[tread]]\nrise = 0.0\n" * 3)
    scene = build_scene(far)
    ex = Executive(scene, AutomatonDecider(make_strategy(None, SPEC)), GRID, PlannerParams())
    cmds = ex.start(_data(scene, humans_standing=False))
    assert len(cmds) == 7 and all(c.p is Mode.PIPM for c in cmds)


def test_executive_opens_the_wait_of_a_predicted_stop() -> None:
    sc = load_scenario(ROOT / "scenarios" / "human_appears.toml")
    scene = build_scene(sc)
    ex = Executive(scene, AutomatonDecider(make_strategy(None, SPEC)), GRID, PlannerParams())
    cmds = ex.start(_data(scene, humans_standing=True))
    stops = [c.k for c in cmds if c.p is Mode.SLM]
    assert stops and ex.waits == {k: OPEN_WAIT_S for k in stops}


def test_strategy_fork_is_independent() -> None:
    strategy = make_strategy(None, SPEC)
    decider = AutomatonDecider(strategy)
    steps = intended_steps(load_scenario(ROOT / "scenarios" / "paper_fig6.toml"), GRID)
    decider.react(steps[0].e, steps[0].q)
    fork = decider.fork()
    state = decider.state
    for st in steps[1:5]:
        fork.react(st.e, st.q)
    assert decider.state == state and fork.state != state


def test_greedy_breaks_s1_on_a_huge_rise_and_the_automaton_does_not() -> None:
    steps = intended_steps(load_scenario(ROOT / "scenarios" / "stairs_huge.toml"), GRID)
    for decider, broken in ((RuleDecider("greedy", GREEDY_TABLE), True),
                            (AutomatonDecider(make_strategy(None, SPEC)), False)):
        mon = SpecMonitor(SPEC)
        labels = []
        for st in steps:
            s, p = decider.react(st.e, st.q)
            labels += [v.clause for v in mon.observe(st.k, DiscreteStep(st.k, st.e, st.q, s,
                                                                        p).valuation())]
        assert ("S1" in labels) is broken, (decider, labels)


def test_open_loop_plans_a_step_onto_the_crack() -> None:
    sc = load_scenario(ROOT / "scenarios" / "stair_crack.toml")
    cmds = open_loop_commands(sc, GRID)
    crack = next(i for i, t in enumerate(sc.treads) if t.crack)
    assert EnvAction.SC not in [c.e for c in cmds]
    assert crack in [c.to_tread for c in cmds]
    plan = plan_steps(cmds, nominal_world(sc).treads, GRID, PlannerParams())
    assert len(plan.steps) == len(cmds)


def _place_robot(scene, d: mujoco.MjData, tread: int) -> None:
    t = scene.scenario.treads[tread]
    home = mujoco.MjData(scene.model)
    scene.reset(home)
    d.qpos[:3] = home.qpos[:3]
    d.qpos[0] = t.x_center
    d.qpos[2] += t.height
    mujoco.mj_forward(scene.model, d)


def _set_humans(scene, d: mujoco.MjData, standing: bool) -> None:
    for h in scene.humans:
        script = HumanScript(h)
        pose = script.standing_pose() if standing else script.update(-1e9, 0.0)
        d.mocap_pos[scene.mocap_id(h)] = pose.pos
        d.mocap_quat[scene.mocap_id(h)] = pose.quat
    mujoco.mj_forward(scene.model, d)


def test_the_stop_ends_when_the_tread_is_seen_clear() -> None:
    """Walk the executive's boundaries up to the stop (robot placed on each step's tread; no
    physics), then hold: while the human stands the wait stays open; once the tread is clear
    the wait is cut so that the relaunch comes human_margin_s after the sensing."""
    sc = load_scenario(ROOT / "tests" / "gate" / "human_flat.toml")
    scene = build_scene(sc)
    params = PlannerParams()
    ex = Executive(scene, AutomatonDecider(make_strategy(None, SPEC)), GRID, params)
    d = _data(scene, humans_standing=True)
    cmds = ex.start(d)
    k_stop = next(c.k for c in cmds if c.p is Mode.SLM)
    plan = plan_steps(cmds, sc.treads, GRID, params, ex.waits)
    for k in range(k_stop + 1):
        _place_robot(scene, d, cmds[k].from_tread)
        out = ex.update(k, d, plan.steps[k].t_start, plan)
        if out is not None:
            plan = plan_steps(out.commands, sc.treads, GRID, params, out.waits)
    assert ex.trace[-1].e is EnvAction.HA and ex.trace[-1].p is Mode.SLM
    hold = next(s for s in plan.segments if s.k == k_stop and s.label == "hold")
    closed = hold.t0 + 2 * params.settle_s + params.close_s
    # the human still stands: no release, however long
    for tau in (closed + 0.05, closed + 1.0, closed + 3.0):
        assert ex.update(k_stop, d, tau, plan) is None
    _set_humans(scene, d, standing=False)
    tau = closed + 3.2
    out = ex.update(k_stop, d, tau, plan)
    assert out is not None and out.waits[k_stop] == pytest.approx(tau - closed)
    new = plan_steps(out.commands, sc.treads, GRID, params, out.waits)
    hold2 = next(s for s in new.segments if s.k == k_stop and s.label == "hold")
    assert hold2.t1 == pytest.approx(tau + params.human_margin_s, abs=1e-6)
    # the plans agree up to now: the replan changes only the future
    for t in (hold.t0, closed, tau):
        assert plan.sample(t).com_pos == pytest.approx(new.sample(t).com_pos, abs=1e-9)


def _walk_to_the_dead_end(scene, params):
    """``random_50`` draw 3's executive walked (robot placed, no physics) to its final stop."""
    ex = Executive(scene, AutomatonDecider(make_strategy(None, SPEC)), GRID, params)
    d = _data(scene, humans_standing=False)
    ex.start(d)
    plan = plan_steps(ex.commands, scene.scenario.treads, GRID, params)
    k = 0
    while k < len(ex.commands):
        _place_robot(scene, d, ex.commands[k].from_tread)
        out = ex.update(k, d, plan.steps[k].t_start, plan)
        if out is not None:
            plan = plan_steps(out.commands, scene.scenario.treads, GRID, params, out.waits)
        k += 1
    _place_robot(scene, d, ex.commands[-1].to_tread)
    return ex, d, plan


def test_a_dead_end_of_the_sensed_chain_continues_when_the_human_is_seen() -> None:
    """``random_50`` draw 3: after ``mu`` at q1_0 onto tread 7, S5 allows the step onto tread
    8 (0.6 m) only out of a stop, so with nobody there the sensed chain ends on tread 7 and the
    walk ends in a final stop. When the human steps onto tread 8 while the robot brakes in it,
    the executive commits the stop (ha, SLM) as the next step and plans the moves beyond it;
    once the final stop's closing swing has begun it does not (the stop closes its free foot
    ahead, the final stop beside)."""
    sc = load_scenario(ROOT / "scenarios" / "random_50.toml", seed=3)
    scene = build_scene(sc)
    params = PlannerParams()
    ex, d, plan = _walk_to_the_dead_end(scene, params)
    k = len(ex.commands)
    assert ex.commands[-1].to_tread == 7 and len(ex.trace) == k
    t_stop = float(plan.step_intervals[-1, 1])
    assert t_stop < plan.final_closing_start() < plan.t_end
    assert ex.update(k, d, t_stop + 1e-3, plan) is None  # nobody there: a dead end
    assert ex.update(k, d, t_stop + 0.15, plan) is None
    _set_humans(scene, d, standing=True)
    before = ex.commands
    out = ex.update(k, d, t_stop + 0.3, plan)
    assert out is not None and len(out.commands) > k + 1
    assert ex.trace[-1] == DiscreteStep(k, EnvAction.HA, ex.trace[-1].q, ex.trace[-1].s,
                                        Mode.SLM)
    assert out.commands[k].from_tread == 7 and out.commands[k + 1].to_tread == 8
    assert out.commands[:k] == before
    # seen only after the closing swing has lifted its foot: the run ends there
    ex, d, plan = _walk_to_the_dead_end(scene, params)
    _set_humans(scene, d, standing=True)
    assert ex.update(k, d, plan.final_closing_start(), plan) is None
    assert len(ex.commands) == k and len(ex.trace) == k
