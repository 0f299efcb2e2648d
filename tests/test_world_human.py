"""The human's kinematic script: parked, walks in when the robot comes near, stands, leaves."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.world.human import (
    PARK_Y,
    WALK_SPEED,
    HumanPhase,
    HumanScript,
    human_placements,
)
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def placement():
    (p,) = human_placements(load_scenario(ROOT / "scenarios/human_appears.toml"))
    return p


def test_placement(placement) -> None:
    sc = load_scenario(ROOT / "scenarios/human_appears.toml")
    t = sc.treads[placement.tread]
    assert placement.tread == 3 and placement.stop_tread == 2
    assert t.x_start < placement.stand_pos[0] < t.x_end
    assert placement.stand_pos[1] == 0.0 and placement.stand_pos[2] == t.height
    assert placement.park_pos[1] == PARK_Y
    assert placement.stand_s == 3.0
    # triggered while the robot is still one tread before the tread it stops on
    assert placement.trigger_x == sc.treads[1].x_start


def test_timeline(placement) -> None:
    s = HumanScript(placement)
    assert s.update(placement.trigger_x - 0.5, 0.0).phase is HumanPhase.PARKED
    assert s.update(placement.trigger_x - 0.1, 5.0).phase is HumanPhase.PARKED
    p = s.update(placement.trigger_x + 0.01, 10.0)  # trigger at t = 10 s
    assert p.phase is HumanPhase.WALKING_IN and p.pos[1] == pytest.approx(PARK_Y)
    walk = PARK_Y / WALK_SPEED
    mid = s.update(0.0, 10.0 + walk / 2)  # the trigger latched: pelvis x no longer matters
    assert mid.phase is HumanPhase.WALKING_IN and mid.pos[1] == pytest.approx(PARK_Y / 2)
    st = s.update(0.0, 10.0 + walk + 0.1)
    assert st.phase is HumanPhase.STANDING and st.pos == placement.stand_pos
    assert s.update(0.0, 10.0 + walk + placement.stand_s - 0.01).phase is HumanPhase.STANDING
    out = s.update(0.0, 10.0 + walk + placement.stand_s + walk / 2)
    assert out.phase is HumanPhase.WALKING_OUT and out.pos[1] == pytest.approx(PARK_Y / 2)
    gone = s.update(0.0, 100.0)
    assert gone.phase is HumanPhase.GONE and gone.pos == placement.park_pos


def test_quaternions_are_unit_and_face_the_robot_when_standing(placement) -> None:
    s = HumanScript(placement)
    q = np.array(s.standing_pose().quat)
    assert np.linalg.norm(q) == pytest.approx(1.0)
    fwd = np.zeros(3)
    mujoco.mju_rotVecQuat(fwd, np.array([1.0, 0, 0]), q)
    np.testing.assert_allclose(fwd, [-1.0, 0, 0], atol=1e-12)  # towards the robot (-x)


def test_driver_writes_only_the_mocap_of_the_human() -> None:
    scene = build_scene(load_scenario(ROOT / "scenarios/human_appears.toml"))
    m = scene.model
    d = mujoco.MjData(m)
    scene.reset(d)
    driver = scene.human_driver()
    qpos, qvel, ctrl = d.qpos.copy(), d.qvel.copy(), d.ctrl.copy()
    (h,) = scene.humans
    d.time = 1.0
    driver.update(d, pelvis_x=h.trigger_x + 0.1)
    d.time = 1.0 + PARK_Y / WALK_SPEED + 0.5
    (pose,) = driver.update(d, pelvis_x=h.trigger_x + 0.1)
    assert pose.phase is HumanPhase.STANDING
    np.testing.assert_allclose(d.mocap_pos[scene.mocap_id(h)], h.stand_pos)
    assert np.array_equal(d.qpos, qpos) and np.array_equal(d.qvel, qvel)
    assert np.array_equal(d.ctrl, ctrl)
