"""A stop inside the walk: stop before a human, hold while the human is there, relaunch.

tests/gate/human_flat.toml: flat treads, a human steps onto tread 3 for 2 s; the intended
steps stop on tread 2 (e = ha, s = ld_af, p = SLM) and then walk to the end. The closed-loop
runs (marker ``sim``) are judged by the driver's own monitors (fall, contact, relation, goal);
on top, as for flat_walk: every landing on its tread (checked where the swing foot touches
down), CoM RMS < 3 cm, zero QP failures, and here the robot's feet stay off the human's tread
while the human is in the corridor. The stop, hold, relaunch and the step onto the human's
tread pass in every run, and so does the whole run to the end since the yaw row of the
walking gains' angular momentum task (``control/walk_tuning.py``: before it the stance foot of
step 4 spun about its toe and the robot fell in step 5 in about 1 run of 3; with it 14 of 14
runs, 8 of them from perturbed starts, walk to the end). With the stop taken out (the ha
step replaced by a walking step onto the human's tread: the open-loop baseline's commands)
the robot walks into the human.

Measured (single-threaded BLAS, the tree of 12 Dec 23:45): no fall, no violation, CoM RMS
0.72 cm, 0 QP failures; the stop's measured apex 0.013 m/s and step length 0.170 m (cell
[0, 0.1] x [0.1, 0.2]); its contact mismatch 0.010-0.012 s of the monitor's 0.05 s (the rear
foot at full stretch flickers in the deceleration); the first step after the relaunch is
still 1.04 cm above its tread at its planned touchdown (it touches down 20-40 ms later).
The closing foot lands within 1 cm of its planned foothold (with the walking foot weight
instead of :data:`~wbl_mujoco.control.walk_tuning.STOP_FOOT_WEIGHT` it ran 2.3 cm past it).

The unit tests check the two things that make the stop walkable: the stop posture of a stop
inside the walk (:class:`~wbl_mujoco.control.stop_posture.StopPosture`: rise in the closing
swing, creep over the stance foot, back down and the creep faded out by the end of the
relaunch) and the planner's lateral plan of the stop (held over the stance foot, a relaunch
whose CoP stays on the rear foot, the final stop's gentle shift to the middle of the feet).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control.drive_result import DriveResult
from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.control.feedback import StopPosture, TouchdownGate
from wbl_mujoco.control.walk_tuning import STOP_COM_HEIGHT, WALK_COM_HEIGHT, WALK_PARAMS
from wbl_mujoco.monitor.relation import CONTACT_TOLERANCE
from wbl_mujoco.phase_space import (
    KeyframeGrid,
    Plan,
    commands_from_steps,
    plan_steps,
)
from wbl_mujoco.robot.model import FOOT_BODIES, FOOT_WIDTH
from wbl_mujoco.run.baselines import nominal_world, open_loop_commands
from wbl_mujoco.run.closed_loop import run_scenario
from wbl_mujoco.spec.vocabulary import EnvAction, Mode
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scenario import Scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.staircase import CORRIDOR_HALF_WIDTH
from wbl_mujoco.world.steps import intended_steps

ROOT = Path(__file__).resolve().parent.parent
GATE = ROOT / "tests" / "gate" / "human_flat.toml"
GRID = KeyframeGrid(3)


def _plan() -> tuple[Scenario, Plan]:
    scenario = load_scenario(GATE)
    commands = commands_from_steps(intended_steps(scenario, GRID))
    return scenario, plan_steps(commands, scenario.treads, GRID, WALK_PARAMS)


def test_the_gate_scenario_stops_once_before_the_human() -> None:
    scenario, plan = _plan()
    stops = [s for s in plan.steps if s.command.p is Mode.SLM]
    assert len(stops) == 1
    cmd = stops[0].command
    assert cmd.e is EnvAction.HA and cmd.to_tread == cmd.from_tread
    assert scenario.treads[cmd.to_tread + 1].human_s is not None
    assert 0 < cmd.k < len(plan.steps) - 1  # inside the walk, not the final stop


def test_mid_walk_stop_posture_rises_creeps_and_returns_to_the_plan() -> None:
    _, plan = _plan()
    sp = StopPosture(plan, height=STOP_COM_HEIGHT)
    (st,) = sp.stops
    step = plan.steps[st.k]
    assert step.command.p is Mode.SLM
    assert st.t_rest < st.t0 < st.t1 < st.t_launch < st.t_out == pytest.approx(step.t_end)
    x_stance = step.foothold[0]
    # up to the rest instant: the plan's own sample
    before = plan.sample(st.t_rest - 0.01)
    assert sp.shape(before) is before
    # held after the closing swing: at the stop height above the soles, over the stance foot
    held = sp.shape(plan.sample(st.t_launch - sp.lower_s - 0.01))
    assert held.contacts[:2] == (True, True)
    assert held.com_pos[2] - step.foothold[2] == pytest.approx(STOP_COM_HEIGHT, abs=1e-6)
    assert held.com_pos[0] == pytest.approx(x_stance + 0.005, abs=1e-6)
    assert np.allclose(held.com_vel, 0.0) and np.allclose(held.com_acc, 0.0)
    # the launch starts at the walking height, from the creep's end, at rest
    launch = sp.shape(plan.sample(st.t_launch))
    assert launch.com_pos[2] - step.foothold[2] == pytest.approx(WALK_COM_HEIGHT, abs=1e-6)
    assert launch.com_pos[0] == pytest.approx(x_stance + 0.005, abs=1e-6)
    # and ends on the plan's own state at the start of the next step
    t = st.t_out - 1e-9
    end, own = sp.shape(plan.sample(t)), plan.sample(t)
    for a, b in ((end.com_pos, own.com_pos), (end.com_vel, own.com_vel),
                 (end.com_acc, own.com_acc)):
        assert np.allclose(a, b, atol=1e-6)
    nxt = plan.sample(st.t_out + 1e-9)
    assert sp.shape(nxt) is nxt
    # velocity and acceleration references are the derivatives of the position reference
    h = 1e-4
    for t in (0.5 * (st.t0 + st.t1), st.t_rest + 0.5, st.t_launch - 0.5 * sp.lower_s,
              0.5 * (st.t_launch + st.t_out)):
        a, m, b = (sp.shape(plan.sample(x)) for x in (t - h, t, t + h))
        assert (b.com_pos - a.com_pos) / (2 * h) == pytest.approx(m.com_vel, abs=1e-3)
        assert (b.com_vel - a.com_vel) / (2 * h) == pytest.approx(m.com_acc, abs=1e-2)
    # the firm pelvis from the closing swing to the relaunch, then the walking gains
    assert not sp.firm(st.t0 - 0.01, st.k)
    assert sp.firm(st.t0 + 0.01, st.k) and sp.firm(st.t_launch - 0.01, st.k)
    assert not sp.firm(st.t_launch + 0.01, st.k)


def test_mid_walk_stop_passes_the_stance_foot_at_the_stop_keyframe_velocity() -> None:
    """The relation monitor measures a step's apex velocity where the CoM passes the stance
    sole: for the stop that must lie in the stop keyframe's cell. The plan's own SLM rests
    behind the stance foot and passes it only in the launch, too fast for that cell."""
    _, plan = _plan()
    sp = StopPosture(plan, height=STOP_COM_HEIGHT)
    (st,) = sp.stops
    step = plan.steps[st.k]
    cell = GRID.cell(step.command.q)

    def passing(shape: bool) -> float:
        for t in np.linspace(step.t_start, st.t_out, 20000):
            r = plan.sample(float(t))
            r = sp.shape(r) if shape else r
            if r.com_pos[0] >= step.foothold[0]:
                return float(r.com_vel[0])
        raise AssertionError("the CoM never passes the stance foot")

    assert cell.v_lo <= passing(shape=True) <= 0.5 * cell.v_hi  # planned 0.03 m/s
    assert passing(shape=False) > cell.v_hi


def test_stop_lateral_holds_over_the_stance_foot_and_relaunches_gently() -> None:
    """Inside the walk the lateral CoM stays over the stance foot from the rest to the relaunch
    (a shift to the middle unloaded the closing foot as it landed), and the relaunch to the
    walking line keeps its CoP on the rear foot (|y''| < 1 m/s^2; from the middle 2.1 m/s^2).
    The final stop shifts to the middle of the feet, gently, after the closing touchdown."""
    _, plan = _plan()
    params = WALK_PARAMS
    for st in (s for s in plan.steps if s.command.p is Mode.SLM):
        segs = {s.label: s for s in plan.segments if s.k == st.command.k}
        stance_y = st.foothold[1]
        inside = stance_y - np.sign(stance_y) * params.stop_inside
        for t in np.linspace(segs["hold"].t0, segs["hold"].t1, 3000):
            r = plan.sample(float(t))
            assert r.com_pos[1] == pytest.approx(inside, abs=1e-9)
            assert abs(r.com_pos[1] - stance_y) < 0.5 * FOOT_WIDTH - 0.02
        launch = [plan.sample(float(t)) for t in np.linspace(segs["launch"].t0,
                                                              segs["launch"].t1 - 1e-6, 500)]
        assert max(abs(r.com_acc[1]) for r in launch) < 1.0
        # the CoP (LIPM: y - y'' z / g) stays on the rear foot's side of the walking line
        assert all(r.com_pos[1] - r.com_acc[1] * r.com_pos[2] / 9.81 < 0.0 for r in launch)
    ts = np.linspace(plan.step_intervals[-1, 1], plan.t_end, 3000)
    final = [plan.sample(float(t)) for t in ts]
    assert max(abs(r.com_acc[1]) for r in final) < 3.0  # over 0.15 s it was 30 m/s^2
    end = plan.sample(plan.t_end)
    assert end.com_pos[1] == pytest.approx(np.mean(np.asarray(end.foot_pos)[:, 1]), abs=1e-9)
    assert end.com_acc[1] == 0.0


@dataclass(frozen=True)
class _Tick:
    t: float
    human_in_corridor: bool
    front_sole_x: float
    soles: np.ndarray  # (2, 3) left, right
    touching: tuple[bool, bool]


def _walk_with_human_watch(driver: ScenarioDriver, duration: float | None = None
                           ) -> tuple[DriveResult, list[_Tick]]:
    scene = driver.scene
    (human,) = scene.humans
    mid = scene.mocap_id(human)
    sites = driver.controller.index.sole_sites
    trace: list[_Tick] = []

    def watch(d: mujoco.MjData, tau: float) -> None:
        soles = d.site_xpos[sites].copy()
        c = driver.last_contacts
        touching = (False, False) if c is None else (
            FOOT_BODIES[0] in c.limbs, FOOT_BODIES[1] in c.limbs)
        trace.append(_Tick(float(d.time), abs(float(d.mocap_pos[mid][1])) <= CORRIDOR_HALF_WIDTH,
                           float(soles[:, 0].max()), soles, touching))

    return driver.run(duration=duration, on_tick=watch), trace


def _touchdown(trace: list[_Tick], foot: int, t: float) -> _Tick | None:
    """The first tick at or after t [s] with ``foot`` touching the world."""
    return next((x for x in trace if x.t >= t and x.touching[foot]), None)


def _drive_human_flat(until_step: int | None = None
                      ) -> tuple[ScenarioDriver, DriveResult, list[_Tick]]:
    """human_flat in closed loop, to the end or until 0.3 s after step ``until_step`` ends."""
    scenario = load_scenario(GATE)
    commands = commands_from_steps(intended_steps(scenario, GRID))
    driver = ScenarioDriver(build_scene(scenario), commands, GRID)
    duration = (None if until_step is None
                else float(driver.plan.step_intervals[until_step, 1]) + 0.3)
    result, trace = _walk_with_human_watch(driver, duration)
    return driver, result, trace


def _assert_steps_walked(driver: ScenarioDriver, result: DriveResult, trace: list[_Tick],
                         last: int) -> None:
    """Steps 0..last: measured, in their relation (no violation), and every swing foot landed
    on its tread: where the step ends (the planned touchdown) and where it touches the world,
    within the touchdown gate's wait (at the planned touchdown the foot may still be
    descending: 1.04 cm above its tread at the first step after the relaunch, measured)."""
    summary = result.summary()
    assert [r.measurement.k for r in result.steps][:last + 1] == list(range(last + 1)), summary
    assert [v for v in result.violations if v.step <= last] == [], summary
    treads = driver.scene.scenario.treads
    for rec in result.steps[:last + 1]:
        tread = treads[rec.to_tread]
        assert tread.x_start <= rec.landing_sole[0] <= tread.x_end, summary
        foot = 1 - driver.plan.steps[rec.measurement.k].stance
        td = _touchdown(trace, foot, rec.measurement.t_end)
        assert td is not None and td.t - rec.measurement.t_end <= TouchdownGate().max_wait, (
            rec.measurement.k, summary)
        x, _, z = td.soles[foot]
        assert tread.x_start <= x <= tread.x_end and abs(z - tread.height) < 0.01, summary


def _assert_stopped_for_the_human(driver: ScenarioDriver, result: DriveResult,
                                  trace: list[_Tick]) -> None:
    summary = result.summary()
    # the stop itself, measured: at rest over the stance foot, the free foot closed beside
    (stop,) = [r for r in result.steps if driver.commands[r.measurement.k].p is Mode.SLM]
    m = stop.measurement
    cell = GRID.cell(driver.commands[m.k].q)
    assert m.apex_velocity is not None and m.step_length is not None
    assert cell.contains(m.apex_velocity, m.step_length), summary
    assert m.contact_mismatch <= CONTACT_TOLERANCE, summary
    # the closing foot lands where planned: the relaunch's length is measured from it
    assert abs(m.step_length - stop.planned_step_length) < 0.01, (
        m.step_length, stop.planned_step_length)
    # the human came, stood and left; the robot kept off its tread while it was there, and
    # stepped onto it after
    human_tread = driver.scene.scenario.treads[driver.scene.humans[0].tread]
    present = [x for x in trace if x.human_in_corridor]
    assert present and present[-1].t - present[0].t >= (human_tread.human_s or 0.0), summary
    assert all(x.front_sole_x < human_tread.x_start for x in present), summary
    assert trace[-1].front_sole_x > human_tread.x_start, summary


@pytest.mark.sim
def test_human_flat_stops_holds_relaunches_and_walks_on() -> None:
    """Up to 0.3 s after the first step past the human's tread ends: the walking steps before
    the stop, the stop (stop, closing swing, hold while the human is there, relaunch) and the
    step onto the human's tread, with no fall, no monitor violation and no QP failure."""
    driver, result, trace = _drive_human_flat(until_step=3)
    summary = result.summary()
    k_stop = next(c.k for c in driver.commands if c.p is Mode.SLM)
    assert k_stop == 2 and not result.fell, summary
    assert result.violations_of("fall") == [] and result.violations_of("contact") == [], summary
    _assert_steps_walked(driver, result, trace, k_stop + 1)
    assert result.com_rms < 0.03 and result.qp_failures == 0, summary
    _assert_stopped_for_the_human(driver, result, trace)


@pytest.mark.sim
def test_human_flat_walks_to_the_end() -> None:
    """The whole run: the stop, the relaunch and the three steps after it to the last tread,
    every step in its relation, the feet off the human's tread while it is there."""
    driver, result, trace = _drive_human_flat()
    summary = result.summary()
    assert not result.fell, summary
    assert len(result.steps) == len(driver.plan.steps), summary
    assert result.violations == (), summary
    _assert_steps_walked(driver, result, trace, len(driver.plan.steps) - 1)
    assert result.com_rms < 0.03 and result.qp_failures == 0, summary
    _assert_stopped_for_the_human(driver, result, trace)
    assert trace[-1].front_sole_x > driver.scene.scenario.treads[-1].x_start, summary


@pytest.mark.sim
def test_without_the_stop_the_robot_walks_into_the_human() -> None:
    scenario = load_scenario(GATE)
    commands = open_loop_commands(scenario, GRID)  # planned on the map: no human, no stop
    human_tread = build_scene(scenario).humans[0].tread
    assert all(c.p is not Mode.SLM for c in commands)
    assert any(c.to_tread == human_tread for c in commands)
    driver = ScenarioDriver(build_scene(scenario), commands, GRID,
                            plan_treads=nominal_world(scenario).treads)
    result = driver.run()
    touches = result.violations_of("contact", "human")
    assert touches, result.summary()
    assert any("foot" in limb for v in touches for limb in v.values["limbs"])


def test_a_stop_inside_the_walk_presses_both_soles_from_its_first_tick() -> None:
    """:meth:`StopPosture.pressed`: the whole SLM step (braking, hold, relaunch), not only
    its firm phase (closing swing to relaunch); no step before or after it."""
    _, plan = _plan()
    posture = StopPosture(plan, STOP_COM_HEIGHT)
    (k,) = [s.command.k for s in plan.steps if s.command.p is Mode.SLM]
    t0, t1 = (float(t) for t in plan.step_intervals[k])
    inside = np.linspace(t0, t1, 200, endpoint=False)
    assert all(posture.pressed(float(t), k) for t in inside)
    assert not posture.firm(t0, k)  # the braking is not firm, and pressed all the same
    for j in (k - 1, k + 1):
        a, b = (float(t) for t in plan.step_intervals[j])
        assert not any(posture.pressed(float(t), j) for t in np.linspace(a, b, 50))


@pytest.mark.sim
def test_the_rear_foot_stays_down_while_a_stop_brakes() -> None:
    """``random_50.toml`` draw 13, closed loop: the executive stops the robot on tread 2 for a
    human (step 2, ld_ah). Its rear foot, 0.6 m behind the braking CoM on the tread below,
    carries only its corners' floor; at the walking floor (2 N a corner) it lifted off for
    0.12 s in the braking (0.05 s allowed, one foot down where ld_ah wants two). With
    :data:`STOP_CORNER_FMIN` over the whole stop it stays down: steps 0-2 pass."""
    scenario = load_scenario(ROOT / "scenarios" / "random_50.toml", seed=13)
    report = run_scenario(scenario, "automaton")
    stop = report.rows[2]
    assert (stop.e, stop.p) == (EnvAction.HA.value, Mode.SLM.value), report.summary()
    assert [v for v in report.violations if v.step <= 2] == [], report.summary()


@pytest.mark.sim
def test_a_walk_ending_before_a_human_stops_for_it_and_walks_on() -> None:
    """``random_50.toml`` draw 3, closed loop, first 11 s: the sensed chain dead-ends on tread 7
    (S5 allows the step onto tread 8 only out of a stop) and the walk ends in a final stop
    there; the human on tread 8 is seen as the robot brakes, the executive commits the stop
    (step 7, ha) and the driver plans it into the walk with the footholds kept. The stop holds
    until the human has left, relaunches onto tread 8 and walks on (before, the run ended
    standing on tread 7, the goal not reached): steps 0-8 pass."""
    scenario = load_scenario(ROOT / "scenarios" / "random_50.toml", seed=3)
    report = run_scenario(scenario, "automaton", duration=11.0)
    rows = report.rows
    assert len(rows) >= 9, report.summary()
    assert (rows[7].e, rows[7].p) == (EnvAction.HA.value, Mode.SLM.value), report.summary()
    assert all(r.verdict == "ok" for r in rows[:9]), report.summary()
    assert [v for v in report.violations if v.step <= 8 and v.monitor != "goal"] == [], \
        report.summary()
