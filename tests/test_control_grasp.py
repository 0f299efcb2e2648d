"""The grasp abstraction and the closed-loop PM swing over the stair_crack gap (issue #5).

The swing runs are closed loop at 1 kHz: the robot moves only by the controller's torques,
MuJoCo's contacts and, while a grasp is closed, the hand-handle ``connect`` equality that the
:class:`GraspManager` activates within 3 cm of the handle (marker ``sim``).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control.grasp import (
    CLOSING_TIMECONST,
    GRASP_RADIUS,
    GRASP_TIMECONST,
    GraspManager,
    grasp_model,
)
from wbl_mujoco.control.handle_swing import HandleSwing
from wbl_mujoco.control.pm_swing import GRASP_COM_AHEAD, GRASP_COM_Y, grasp_com
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot.model import JOINT_NAMES
from wbl_mujoco.robot.robot_index import RobotIndex
from wbl_mujoco.world.handle import grasp_equality_name
from wbl_mujoco.world.parse import load_scenario
from wbl_mujoco.world.scene import build_scene

pytestmark = pytest.mark.sim

CRACK = Path(__file__).resolve().parents[1] / "scenarios" / "stair_crack.toml"


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(CRACK)


@pytest.fixture(scope="module")
def scene(scenario):
    return grasp_model(build_scene(scenario))


def _place_grasp_site(scene, data, index, hand, target):
    """Translate the whole robot (set-up, not a run) so ``hand``'s grasp site is at target."""
    mujoco.mj_forward(scene.model, data)
    offset = target - data.site_xpos[index.grasp_sites[hand]]
    data.qpos[index.qpos_adr: index.qpos_adr + 3] += offset
    mujoco.mj_forward(scene.model, data)


def test_grasp_closes_only_within_3cm_and_releases(scene):
    model = scene.model
    index = RobotIndex.from_model(model)
    data = mujoco.MjData(model)
    scene.reset(data)
    handle = scene.handles[0]
    site = np.array(handle.pos)
    eq = model.equality(grasp_equality_name(handle.tread, "right")).id
    grasp = GraspManager(model, scene.handles, index)
    grasp.request("right", handle.tread)
    _place_grasp_site(scene, data, index, 1, site + np.array([0.05, 0.0, 0.0]))
    assert grasp.update(data) == []
    assert not grasp.grasping("right") and data.eq_active[eq] == 0
    _place_grasp_site(scene, data, index, 1, site + np.array([0.0, 0.0, -0.031]))
    grasp.update(data)
    assert not grasp.grasping("right") and data.eq_active[eq] == 0
    _place_grasp_site(scene, data, index, 1, site + np.array([0.02, 0.0, -0.01]))
    events = grasp.update(data)
    assert grasp.grasping("right") and grasp.any_grasping and data.eq_active[eq] == 1
    assert not grasp.grasping("left")
    assert len(events) == 1 and events[0].closed
    assert events[0].distance == pytest.approx(np.hypot(0.02, 0.01), abs=1e-9)
    assert events[0].distance <= GRASP_RADIUS
    assert model.eq_solref[eq, 0] == pytest.approx(CLOSING_TIMECONST)
    data.time += 1.0  # the grasp has closed fully
    grasp.update(data)
    assert model.eq_solref[eq, 0] == pytest.approx(GRASP_TIMECONST)
    grasp.release("right")
    events = grasp.update(data)
    assert not grasp.grasping("right") and data.eq_active[eq] == 0
    assert len(events) == 1 and not events[0].closed
    # released and not requested again: moving in does not re-grasp
    grasp.update(data)
    assert not grasp.grasping("right")


def test_grasp_rejects_unknown_handle_and_hand(scene):
    index = RobotIndex.from_model(scene.model)
    grasp = GraspManager(scene.model, scene.handles, index)
    with pytest.raises(WblError, match="no handle over tread 0"):
        grasp.request("right", 0)
    with pytest.raises(WblError, match="hand must be one of"):
        grasp.request("middle", scene.handles[0].tread)


def test_grasp_model_excludes_only_hand_handle_pairs(scene):
    model = scene.model
    pairs = {(model.body(a).name, model.body(b).name) for a, b in _excluded(model)}
    handle = scene.handles[0].body
    assert pairs == {("robot/left_hand", handle), ("robot/right_hand", handle)}


def _excluded(model):
    """Body id pairs of the model's contact exclusions (signature body1 << 16 | body2)."""
    sigs = [int(s) for s in model.exclude_signature]
    return [(s >> 16, s & 0xFFFF) for s in sigs]


@pytest.fixture(scope="module")
def swing_run(scenario):
    swing = HandleSwing(scenario)
    free = swing.index.grasp_sites[1 - swing.hand]
    swing.free_hand_after_release = []  # (3,) free hand minus pelvis [m], per tick

    def record(t: float, data: mujoco.MjData, phase: str) -> None:
        if phase in ("recover", "stand"):
            swing.free_hand_after_release.append(
                data.site_xpos[free] - data.xpos[swing.index.root_body])

    return swing, swing.run(4.0, on_tick=record)


def test_swing_lands_on_the_far_tread(swing_run):
    swing, res = swing_run
    # no monitor fired: no fall, no gap floor, no link but feet and hands touched the world
    assert res.violations == [], [str(v) for v in res.violations[:5]]
    assert res.qp_failures == 0
    closed = [e for e in res.grasp_events if e.closed]
    opened = [e for e in res.grasp_events if not e.closed]
    assert len(closed) == 1 and closed[0].distance <= GRASP_RADIUS
    assert len(opened) == 1 and opened[0].t > res.t_touchdown > res.t_lift > closed[0].t
    # it really hung: about a half period on the arm alone, feet clear of the treads' top
    assert res.t_touchdown - res.t_lift > 0.6
    assert res.min_foot_clearance > 0.03
    assert res.com_speed_max > 0.6
    # both feet flat on the far tread, all corners in contact with it, standing still
    after = swing.after
    corners = swing.data.geom_xpos[np.asarray(swing.index.corner_geoms).ravel()]
    assert np.all(corners[:, 0] > after.x_start) and np.all(corners[:, 0] < after.x_end)
    assert np.all(np.abs(corners[:, 2] - 0.01 - after.height) < 0.005)
    com = swing.controller.kin.com
    soles = res.soles_final
    assert abs(com[0] - soles[:, 0].mean()) < 0.03 and abs(com[1] - soles[:, 1].mean()) < 0.03
    assert np.linalg.norm(swing.controller.kin.com_velocity()) < 0.02
    # the arm's own torques held the robot while it hung (not a passive, torque-free arm)
    assert res.peak_arm_torque_ratio > 0.3


def test_the_free_hand_comes_down_beside_its_hip_after_the_release(swing_run):
    """From the release on, the hand that did not grasp has a reference down beside its own
    hip. Without one (the posture task alone) it went up to 0.94 m above the pelvis and 0.45 m
    out to its side (paper_fig6: its forearm then came within 4 cm of a rail post)."""
    swing, _ = swing_run
    rel = np.array(swing.free_hand_after_release)
    assert len(rel) > 1000
    side = 1.0 if swing.hand == 1 else -1.0  # the free hand's side: +y for the left hand
    assert np.max(rel[:, 2]) < 0.5, np.max(rel[:, 2])
    assert np.max(side * rel[:, 1]) < 0.4, np.max(side * rel[:, 1])
    assert 0.1 < side * rel[-1, 1] < 0.3 and rel[-1, 2] < 0.0, rel[-1]


def test_swing_without_grasp_falls(scenario):
    """The same run with the grasp disabled (the equality never closes, the controller still
    believes the hand holds): the robot falls toward the gap, and the monitors report it."""
    res = HandleSwing(scenario).run(4.0, grasp_enabled=False)
    assert res.grasp_events == []
    clauses = res.clauses()
    assert ("fall", "pelvis_height") in clauses or ("fall", "tilt") in clauses \
        or ("contact", "gap") in clauses, clauses


def test_grasp_pose_does_not_depend_on_where_the_arms_were(scenario):
    """The reach's CoM target (``grasp_com``: the static IK of the grasping pose) from the
    standing start and from the same start with the arms and waist 0.05 rad away: the same
    pose. Solved from the arms as they were, some such starts ended on straight knees with the
    torso rolled and a foot off its sole target, a CoM 10 cm from its target."""
    swing = HandleSwing(scenario)
    m, ctl = swing.model, swing.controller
    d = mujoco.MjData(m)
    swing.scene.reset(d)
    mujoco.mj_forward(m, d)
    ctl.reset(d)
    com_xy = np.r_[swing.stance0[0, 0] + GRASP_COM_AHEAD, GRASP_COM_Y]
    home = grasp_com(ctl, m, d, swing.hand, swing.pivot, swing.stance0, com_xy)
    rng = np.random.default_rng(0)
    for name in JOINT_NAMES:
        if any(part in name for part in ("waist", "shoulder", "elbow")):
            adr = int(m.joint(swing.index.prefix + name).qposadr[0])
            d.qpos[adr] += 0.05 * rng.choice((-1.0, 1.0))  # a set-up, not a run
    mujoco.mj_forward(m, d)
    moved = grasp_com(ctl, m, d, swing.hand, swing.pivot, swing.stance0, com_xy)
    assert np.linalg.norm(moved - home) < 1e-3, (home, moved)
    assert np.linalg.norm(home[:2] - com_xy) < 0.02, (home, com_xy)
