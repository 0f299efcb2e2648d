"""Sensing from the compiled scene: for every step the sensed e and step-length level equal the
intended ones, on the shipped files and on random scenarios of several seeds."""

from __future__ import annotations

import time
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.phase_space.keyframes import KeyframeGrid
from wbl_mujoco.spec.vocabulary import EnvAction
from wbl_mujoco.world.human import HumanScript
from wbl_mujoco.world.parse import load_scenario, parse_scenario
from wbl_mujoco.world.scene import Scene, build_scene
from wbl_mujoco.world.sensing import (
    GAP_DROP,
    RAY_START,
    SCAN_DX,
    SCAN_RANGE,
    TerrainSensor,
    sense,
)
from wbl_mujoco.world.steps import IntendedStep, intended_steps

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "scenarios").glob("*.toml"))
GRID = KeyframeGrid(3)


def _stand_robot_on(scene: Scene, data: mujoco.MjData, step: IntendedStep) -> None:
    """Robot at home moved onto the step's start tread; the human of a stop step standing."""
    scene.reset(data)
    t = scene.scenario.treads[step.from_tread]
    data.qpos[0] = t.x_center
    data.qpos[2] += t.height
    for h in scene.humans:
        if step.e is EnvAction.HA and h.tread == step.tread:
            pose = HumanScript(h).standing_pose()
            data.mocap_pos[scene.mocap_id(h)] = pose.pos
            data.mocap_quat[scene.mocap_id(h)] = pose.quat
    mujoco.mj_forward(scene.model, data)


def _check_all_steps(scene: Scene) -> int:
    sc = scene.scenario
    sensor = TerrainSensor(scene.model)
    data = mujoco.MjData(scene.model)
    steps = intended_steps(sc, GRID)
    for step in steps:
        _stand_robot_on(scene, data, step)
        got = sensor.sense(data)
        assert got is not None, step
        assert got.e is step.e, (sc.source, step, got)
        landing = sc.treads[step.to_tread]
        here = sc.treads[step.from_tread]
        if step.e is EnvAction.HA:
            assert got.human
            continue
        assert not got.human
        assert got.rise == pytest.approx(landing.height - here.height, abs=1e-6)
        assert got.landing_x_start == pytest.approx(landing.x_start, abs=1e-3)
        assert got.step_length == pytest.approx(landing.length, abs=2e-3)
        if step.q.is_normal:
            assert GRID.level_of_step_length(got.step_length) == step.q.l, (step, got)
        if step.e is EnvAction.SC:
            gap = sc.treads[step.tread]
            assert got.gap == pytest.approx((gap.x_start, gap.x_end), abs=1e-3)
        else:
            assert got.gap is None
    return len(steps)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_sensed_equals_intended_on_shipped_files(path: Path) -> None:
    assert _check_all_steps(build_scene(load_scenario(path))) > 0


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_sensed_equals_intended_on_random_scenarios(seed: int) -> None:
    text = (f"seed = {seed}\n[random]\ntreads = 30\np_huge = 0.3\np_crack = 0.12\n"
            "p_human = 0.12\np_length = 0.5\n")
    sc = parse_scenario(text, f"random_{seed}.toml")
    events = {s.e for s in intended_steps(sc, GRID)}
    assert len(events) >= 4  # a varied sequence, not a flat walk
    _check_all_steps(build_scene(sc))


def test_sensing_reads_the_scene_not_the_file() -> None:
    """Raise tread 2 in the compiled model: the sensed action follows the geometry."""
    scene = build_scene(load_scenario(ROOT / "scenarios/flat_walk.toml"))
    m, d = scene.model, mujoco.MjData(scene.model)
    step = intended_steps(scene.scenario, GRID)[1]  # tread 1 -> 2, flat: mu
    _stand_robot_on(scene, d, step)
    assert sense(m, d).e is EnvAction.MU
    m.geom_pos[m.geom("tread_2").id][2] += 0.15
    mujoco.mj_forward(m, d)
    got = sense(m, d)
    assert got.e is EnvAction.HU and got.rise == pytest.approx(0.15)
    m.geom_pos[m.geom("tread_2").id][2] -= 0.60
    mujoco.mj_forward(m, d)
    assert sense(m, d).e is EnvAction.SC  # deep below: a gap, tread 3 is the landing


def test_human_walking_in_is_seen_only_once_over_the_tread() -> None:
    scene = build_scene(load_scenario(ROOT / "scenarios/human_appears.toml"))
    m, d = scene.model, mujoco.MjData(scene.model)
    (h,) = scene.humans
    stop = next(s for s in intended_steps(scene.scenario, GRID) if s.e is EnvAction.HA)
    _stand_robot_on(scene, d, stop)  # puts the human on its tread
    sensor = TerrainSensor(m)
    assert sensor.sense(d).e is EnvAction.HA
    mid = scene.mocap_id(h)
    d.mocap_pos[mid] = h.park_pos
    mujoco.mj_forward(m, d)
    assert sensor.sense(d).e is EnvAction.MU
    d.mocap_pos[mid] = (h.stand_pos[0], 0.9, h.stand_pos[2])  # still at the corridor's side
    mujoco.mj_forward(m, d)
    assert sensor.sense(d).e is EnvAction.MU


def test_past_the_last_tread_nothing_is_sensed() -> None:
    scene = build_scene(load_scenario(ROOT / "scenarios/flat_walk.toml"))
    m, d = scene.model, mujoco.MjData(scene.model)
    scene.reset(d)
    last = scene.scenario.treads[-1]
    d.qpos[0] = last.x_center
    mujoco.mj_forward(m, d)
    assert sense(m, d) is None


def test_sensing_is_cheap() -> None:
    scene = build_scene(load_scenario(ROOT / "scenarios/paper_fig7.toml"))
    sensor = TerrainSensor(scene.model)
    d = mujoco.MjData(scene.model)
    step = intended_steps(scene.scenario, GRID)[10]
    _stand_robot_on(scene, d, step)
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        sensor.sense(d)
        times.append(time.perf_counter() - t0)
    assert float(np.median(times)) < 0.02  # [s]; measured about 2-3 ms


def test_robot_body_over_the_next_tread_is_seen_through() -> None:
    """Robot standing with its toes past the front edge: the edge is still found exactly."""
    scene = build_scene(load_scenario(ROOT / "scenarios/stairs_huge.toml"))
    m, d = scene.model, mujoco.MjData(scene.model)
    scene.reset(d)
    here, nxt = scene.scenario.treads[1], scene.scenario.treads[2]
    d.qpos[0] = here.x_end - 0.08  # sole centres 0.035 ahead, toes ~0.1 past the edge
    d.qpos[2] += nxt.height + 0.02  # standing on air, level with the next tread's top
    mujoco.mj_forward(m, d)
    sensor = TerrainSensor(m)
    got = sensor.sense(d, x_stance=here.x_center, z_stance=here.height)
    assert got.e is EnvAction.MU
    assert got.landing_x_start == pytest.approx(nxt.x_start, abs=1e-3)
    assert got.stance_x_end == pytest.approx(here.x_end, abs=1e-3)


def test_a_ray_through_the_seam_of_two_treads_is_not_a_gap() -> None:
    """``random_50.toml`` draw 5: sensed from tread 13's centre, the sample at the shared face
    of treads 13 and 14 (same height) passes between the boxes to the floor; that is no crack
    (MIN_GAP). The real crack (tread 12) is still one."""
    sc = load_scenario(ROOT / "scenarios/random_50.toml", seed=5)
    scene = build_scene(sc)
    sensor = TerrainSensor(scene.model)
    data = mujoco.MjData(scene.model)
    mujoco.mj_forward(scene.model, data)
    t13 = sc.treads[13]
    xs = t13.x_center + np.arange(0.0, SCAN_RANGE + 1e-9, SCAN_DX)  # the sensor's samples
    at_seam = float(xs[np.argmin(np.abs(xs - t13.x_end))])
    seam = sensor._terrain(data, at_seam, t13.height + RAY_START)
    assert seam is not None and seam[0] < t13.height - GAP_DROP  # the ray did fall through
    got = sensor.sense(data, t13.x_center, t13.height)
    assert got.e is EnvAction.MU and got.gap is None
    assert got.landing_x_start == pytest.approx(sc.treads[14].x_start, abs=1e-3)
    t11 = sc.treads[11]
    crack = sensor.sense(data, t11.x_center, t11.height)
    assert crack.e is EnvAction.SC
    assert crack.gap == pytest.approx((sc.treads[12].x_start, sc.treads[12].x_end), abs=1e-3)
