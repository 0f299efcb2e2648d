"""Physical monitors on real MuJoCo scenes: each catches a deliberately wrong run and stays
silent on a right one."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wbl_mujoco.monitor import ContactMonitor, ContactReader, FallMonitor, GoalMonitor
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.world.parse import parse_scenario
from wbl_mujoco.world.scene import build_scene

TEXT = """
name = "monitor_test"
[[tread]]
[[tread]]
[[tread]]
crack = true
[[tread]]
rise = 0.0
[[tread]]
rise = 0.0
human_s = 2.0
"""


@pytest.fixture(scope="module")
def scene():
    return build_scene(parse_scenario(TEXT, "monitor_test.toml"))


def _setup(scene):
    model = scene.model
    data = mujoco.MjData(model)
    scene.reset(data)
    index = RobotIndex.from_model(model)
    return model, data, index


def _standing_height(data, index) -> float:
    return float(data.xpos[index.root_body][2])


def test_home_is_silent(scene) -> None:
    model, data, index = _setup(scene)
    reader = ContactReader(model, index)
    fall = FallMonitor(index, scene.scenario.treads, _standing_height(data, index))
    contact = ContactMonitor()
    cs = reader.read(data)
    assert cs.feet == 2 and cs.hands == 0
    assert cs.limbs == {"left_foot", "right_foot"}
    assert fall.observe(0, 0.0, data, cs) == []
    assert contact.observe(0, 0.0, cs) == []


def test_unpowered_robot_falls_and_links_touch(scene) -> None:
    model, data, index = _setup(scene)
    reader = ContactReader(model, index)
    fall = FallMonitor(index, scene.scenario.treads, _standing_height(data, index))
    contact = ContactMonitor()
    clauses = set()
    links = []
    while data.time < 2.0:
        mujoco.mj_step(model, data)  # zero torques: the model is actuated, not held
        cs = reader.read(data)
        clauses |= {v.clause for v in fall.observe(0, data.time, data, cs)}
        new = contact.observe(0, data.time, cs)
        clauses |= {v.clause for v in new}
        links += [v for v in new if v.clause == "link"]
    assert "pelvis_height" in clauses
    assert "link" in clauses
    # the violation names the robot geom and the world geom that touched
    (v,) = links
    robot_geom, world_geom = v.values["links"][0]
    assert robot_geom.startswith("robot/") and f"{robot_geom} on {world_geom}" in v.message


def test_robot_dropped_into_the_gap_touches_its_floor(scene) -> None:
    model, data, index = _setup(scene)
    gap = scene.scenario.treads[2]
    data.qpos[index.qpos_adr] = gap.x_center  # initial state of the test: above the gap
    mujoco.mj_forward(model, data)
    reader = ContactReader(model, index)
    contact = ContactMonitor()
    seen = []
    while data.time < 2.0 and not seen:
        mujoco.mj_step(model, data)
        seen = [v for v in contact.observe(3, data.time, reader.read(data)) if v.clause == "gap"]
    assert seen and seen[0].step == 3


def test_human_contact_is_caught(scene) -> None:
    model, data, index = _setup(scene)
    h = scene.humans[0]
    mid = scene.mocap_id(h)
    pelvis = data.xpos[index.root_body]
    data.mocap_pos[mid] = [pelvis[0] + 0.15, pelvis[1], 0.0]  # the human walks into the robot
    mujoco.mj_forward(model, data)
    cs = ContactReader(model, index).read(data)
    assert cs.touches("human")
    v = ContactMonitor().observe(1, 0.0, cs)
    assert "human" in {x.clause for x in v}


def test_goal_monitor() -> None:
    scenario = parse_scenario(TEXT, "t.toml")
    goal = GoalMonitor(scenario.treads)
    last = scenario.treads[-1]
    assert goal.observe(5, 9.0, [last.x_center - 0.05, last.x_center + 0.05]) == []
    assert goal.observe(5, 9.0, [last.x_start - 0.3, last.x_center])[0].clause == "goal"
    assert np.isfinite(last.x_center)


def test_surface_normal_points_from_the_world_into_the_limb(scene) -> None:
    """The tread under a standing foot faces +z (the force-weighted mean of the sole corners'
    contact normals, whichever geom MuJoCo lists first); no contact, no normal."""
    model, data, index = _setup(scene)
    for _ in range(50):  # settle onto the soft contacts
        mujoco.mj_step(model, data)
    reader = ContactReader(model, index)
    out = np.zeros(3)
    n = reader.surface_normal(data, "left_foot", "tread", out)
    assert n is out
    np.testing.assert_allclose(n, [0.0, 0.0, 1.0], atol=1e-3)
    assert reader.surface_normal(data, "left_hand", "rail") is None
    assert reader.surface_normal(data, "right_foot", "rail") is None
