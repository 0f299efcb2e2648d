"""Walking scenarios in MuJoCo physics at 1 kHz through the scenario driver (marker ``sim``).

Each run plans the scenario's intended steps (``commands_from_steps``), sets the initial state
from the IK at the plan's first instant, and walks it closed loop: the robot moves only by the
controller's torques and MuJoCo's contact forces. The monitors judge it (no re-implemented
checks): FallMonitor (pelvis above 0.6 of standing height, torso tilt < 30 deg), ContactMonitor
(no link but feet and hands touches the world), RelationMonitor (measured apex velocity and step
length in the step's keyframe cell, contacts realise s_k, mode p_k), GoalMonitor (last tread).
On top: every swing foot lands on its tread, CoM tracking RMS < 3 cm, zero QP failures.

test_flat_walk and test_stairs_moderate pass the full bar (final stop and 1 s hold included).
Measured (single-threaded BLAS, as the test session runs): flat_walk apex 0.600-0.640 m/s
(cell [0.5, 0.7]), CoM RMS 0.66 cm, torso tilt <= 11 deg; stairs_moderate apex 0.59-0.66
m/s, step lengths within 4 mm of the plan, landings within 2 mm of their treads' height, CoM
RMS 0.82 cm, torso tilt <= 11 deg, no QP failure (the gains and the -1.2 rad ankle range:
see WALK_GAINS and WALK_COM_HEIGHT in wbl_mujoco/control/driver.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbl_mujoco.control.drive_result import DriveResult
from wbl_mujoco.control.driver import ScenarioDriver
from wbl_mujoco.control.feedback import (
    RealTimeClock,
    StopPosture,
    TimeShiftClock,
    TouchdownGate,
)
from wbl_mujoco.phase_space import KeyframeGrid, commands_from_steps
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene
from wbl_mujoco.world.steps import intended_steps

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
GRID = KeyframeGrid(3)


def make_driver(name: str) -> ScenarioDriver:
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    commands = commands_from_steps(intended_steps(scenario, GRID))
    return ScenarioDriver(build_scene(scenario), commands, GRID)


def drive(name: str) -> tuple[DriveResult, ScenarioDriver]:
    driver = make_driver(name)
    return driver.run(), driver


def assert_walked(result: DriveResult, driver: ScenarioDriver) -> None:
    summary = result.summary()
    assert not result.fell, summary
    assert len(result.steps) == len(driver.plan.steps), summary
    assert result.violations == (), summary
    treads = driver.scene.scenario.treads
    for rec in result.steps:
        tread = treads[rec.to_tread]
        x, _, z = rec.landing_sole
        assert tread.x_start <= x <= tread.x_end, summary
        assert abs(z - tread.height) < 0.01, summary
    assert result.com_rms < 0.03, summary
    assert result.qp_failures == 0, summary


@pytest.mark.sim
def test_flat_walk() -> None:
    result, driver = drive("flat_walk")
    assert_walked(result, driver)


@pytest.mark.sim
def test_stairs_moderate() -> None:
    """Up three rises (+0.05, +0.08, +0.06 m), a landing, down three drops with 0.7 m steps,
    the final stop and its 1 s hold, with the full bar of test_flat_walk."""
    result, driver = drive("stairs_moderate")
    assert_walked(result, driver)


@pytest.mark.sim
def test_flat_walk_steps() -> None:
    """What flat_walk meets today (the full bar is test_flat_walk), over its 7 walking steps
    (until 0.3 s after the last touchdown): no fall, no forbidden contact, zero QP failures,
    every step landing on its tread with its step length in the keyframe cell, the contacts
    realising s_k, and the apex velocity within 0.05 m/s of its cell."""
    driver = make_driver("flat_walk")
    result = driver.run(duration=float(driver.plan.step_intervals[-1, 1]) + 0.3)
    summary = result.summary()
    assert not result.fell, summary
    assert len(result.steps) == 7, summary
    assert result.violations_of("fall") == [] and result.violations_of("contact") == [], summary
    assert result.violations_of("relation", "contact_set") == [], summary
    assert result.violations_of("relation", "mode") == [], summary
    assert result.qp_failures == 0, summary
    for rec in result.steps:
        m = rec.measurement
        cell = GRID.cell(driver.commands[m.k].q)
        assert m.step_length is not None and cell.l_lo <= m.step_length <= cell.l_hi, summary
        assert m.apex_velocity is not None, summary
        assert cell.v_lo - 0.05 <= m.apex_velocity <= cell.v_hi + 0.05, summary
        tread = driver.scene.scenario.treads[rec.to_tread]
        assert tread.x_start <= rec.landing_sole[0] <= tread.x_end, summary
        assert abs(rec.landing_sole[2] - tread.height) < 0.01, summary


def test_time_shift_clock_follows_measured_progress() -> None:
    class Ref:
        com_pos = np.array([1.0, 0.0, 0.8])
        com_vel = np.array([0.5, 0.0, 0.0])

    class FakePlan:
        t_end = 10.0

    clock = TimeShiftClock(FakePlan(), gain=8.0)  # type: ignore[arg-type]
    clock.advance(0.001, np.array([0.98, 0.0, 0.8]), np.zeros(3), Ref())  # lags 2 cm = 40 ms
    assert clock.rate == pytest.approx(1.0 - 8.0 * 0.04)
    clock.advance(0.001, np.array([1.2, 0.0, 0.8]), np.zeros(3), Ref())  # far ahead: capped
    assert clock.rate == pytest.approx(1.3)
    slow = Ref()
    slow.com_vel = np.zeros(3)
    clock.advance(0.001, np.array([0.5, 0.0, 0.8]), np.zeros(3), slow)  # standing: rate 1
    assert clock.rate == 1.0
    real = RealTimeClock(FakePlan())  # type: ignore[arg-type]
    real.advance(0.25, np.zeros(3), np.zeros(3), Ref())
    assert real.time == 0.25


def test_touchdown_gate_waits_for_contact() -> None:
    gate = TouchdownGate(descent=0.1, max_wait=0.003)
    # planned touchdown of the left foot, not touching yet: held out of the support set
    feet, waits = gate.gate((True, True), (False, True), (False, True), 0.001)
    assert feet == (False, True) and waits[0] == 0.0 and np.isnan(waits[1])
    feet, waits = gate.gate((True, True), (False, True), (False, True), 0.001)
    assert feet == (False, True) and waits[0] == pytest.approx(0.001)
    # touching: it joins
    feet, _ = gate.gate((True, True), (False, True), (True, True), 0.001)
    assert feet == (True, True)
    # never touching: it joins after max_wait
    gate = TouchdownGate(descent=0.1, max_wait=0.002)
    for _ in range(2):
        feet, _ = gate.gate((True, True), (False, True), (False, True), 0.001)
        assert feet == (False, True)
    feet, _ = gate.gate((True, True), (False, True), (False, True), 0.001)
    assert feet == (True, True)


def test_stop_posture_raises_and_centres_the_final_com() -> None:
    driver = make_driver("flat_walk")
    plan = driver.plan
    sp = StopPosture(plan, height=0.80, centre_s=0.3)
    assert sp.active and plan.step_intervals[-1, 1] < sp.t0 < sp.t1 < plan.t_end
    # before the closing swing: the plan's own sample
    before = plan.sample(sp.t0 - 0.01)
    assert sp.shape(before) is before
    # the closing swing's touchdown: the CoM at the stop height above the soles
    end = sp.shape(plan.sample(plan.t_end))
    soles = np.asarray(end.foot_pos)
    assert end.com_pos[2] - soles[:, 2].mean() == pytest.approx(0.80, abs=1e-6)
    assert end.com_pos[:2] == pytest.approx(soles[:, :2].mean(axis=0), abs=1e-6)
    assert np.allclose(end.com_vel, 0.0) and np.allclose(end.com_acc, 0.0)
    # in the blend the velocity reference is the derivative of the position reference
    t, h = 0.5 * (sp.t0 + sp.t1), 1e-4
    a, b, mid = (sp.shape(plan.sample(x)) for x in (t - h, t + h, t))
    assert (b.com_pos - a.com_pos) / (2 * h) == pytest.approx(mid.com_vel, abs=1e-3)
    assert mid.com_pos[2] > plan.sample(t).com_pos[2]
