"""The controller's API without long runs: reset, support switching, QP caching, ctrl writing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control import (
    DOUBLE_SUPPORT,
    LEFT_SUPPORT,
    CoMReference,
    FrameReference,
    SupportSet,
    TaskReferences,
    WholeBodyController,
)
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import flat_ground_model


@pytest.fixture(scope="module")
def scene():
    model = flat_ground_model("robot/")
    return model, WholeBodyController(model)


def _home(model, ctl):
    data = mujoco.MjData(model)
    data.qpos[ctl.index.qpos_slice] = ctl.index.home_qpos(model)
    mujoco.mj_forward(model, data)
    ctl.set_support(DOUBLE_SUPPORT)
    ctl.reset(data)
    return data


def test_reset_holds_current_state(scene):
    model, ctl = scene
    _home(model, ctl)
    assert ctl.references is not None
    np.testing.assert_allclose(ctl.references.com.position, ctl.kin.com)
    assert ctl.support == DOUBLE_SUPPORT


def test_step_writes_clipped_torques_and_holds_still(scene):
    model, ctl = scene
    data = _home(model, ctl)
    for _ in range(50):
        info = ctl.step(data)
        mujoco.mj_step(model, data)
    assert info.qp.ok
    np.testing.assert_array_equal(data.ctrl[ctl.index.actuator_ids], info.tau)
    assert np.all(info.tau <= ctl.index.ctrl_high) and np.all(info.tau >= ctl.index.ctrl_low)
    assert np.linalg.norm(info.com - info.com_ref) < 1e-3
    # forces: the feet carry the weight (vertical sum = m g within the CoM acceleration)
    fz = sum(c.normal_force(info.qp.forces[c.name]) for c in ctl.foot_contacts)
    assert fz == pytest.approx(ctl.kin.mass * 9.81, rel=0.02)


def test_support_switch_builds_one_qp_per_set(scene):
    model, ctl = scene
    data = _home(model, ctl)
    ctl.step(data)
    double = ctl.qp
    ctl.set_support(LEFT_SUPPORT)
    single = ctl.qp
    assert single is not double and single.names == ("left_foot",)
    assert (single.n, single.n_eq) == (28 + 12, 12)
    ctl.set_support(DOUBLE_SUPPORT)
    assert ctl.qp is double  # reused, not rebuilt
    grasp = SupportSet(left_foot=True, right_foot=True, right_hand=True)
    ctl.set_support(grasp)
    assert ctl.qp.names == ("left_foot", "right_foot", "right_hand")
    assert ctl.qp.n == 28 + 24 + 3
    ctl.set_support(DOUBLE_SUPPORT)


def test_swing_foot_reference_reaches_qp_task(scene):
    model, ctl = scene
    data = _home(model, ctl)
    pose = ctl.kin.frame_pose(ctl.foot_contacts[1].frame)
    target = pose.translation + np.array([0.0, 0.0, 0.02])
    ctl.set_support(LEFT_SUPPORT)
    ctl.set_references(
        TaskReferences(com=CoMReference(ctl.kin.com), feet=(None, FrameReference(target)))
    )
    tasks = ctl._set_targets(ctl.references, ctl.joint_reference)
    assert ctl.foot_tasks[1] in tasks and ctl.foot_tasks[0] not in tasks
    np.testing.assert_allclose(ctl.foot_tasks[1].compute_error(ctl.kin), [0.0, 0.0, 0.02, 0, 0, 0],
                               atol=1e-9)
    ctl.set_support(DOUBLE_SUPPORT)
    del data


def test_toe_down_lowers_only_the_pitch_row_of_an_allowed_swing_foot_at_its_limit(scene):
    """A swing foot whose caller allows toe-down and whose ankle sits within the rule's margin
    of its dorsiflexion limit has its task's pitch row (world y) at the rule's share; not
    allowed, or away from the limit, every row weighs the same."""
    from wbl_mujoco.control.swing_pitch import PITCH_ROW

    model, ctl = scene
    data = _home(model, ctl)
    ctl.set_support(LEFT_SUPPORT)
    ctl.set_references(TaskReferences(com=CoMReference(ctl.kin.com)))
    task = ctl.foot_tasks[1]
    a = ctl._ankle_q[1]
    lower = float(ctl.robot.model.lowerPositionLimit[a])
    try:
        for allowed, q, scaled in ((True, lower + 0.05, True), (False, lower + 0.05, False),
                                   (True, lower + 0.3, False)):
            ctl.kin.q[a] = q
            ctl.allow_toe_down((False, allowed))
            ctl._set_targets(ctl.references, ctl.joint_reference)
            w = task.compute_qp_objective(ctl.kin).weight
            share = ctl.toe_down_rule.share if scaled else 1.0
            np.testing.assert_allclose(w[PITCH_ROW], share * task.weight[PITCH_ROW])
            np.testing.assert_allclose(np.delete(w, PITCH_ROW), np.delete(task.weight,
                                                                           PITCH_ROW))
    finally:
        ctl.allow_toe_down((False, False))
        ctl.set_support(DOUBLE_SUPPORT)
        ctl.reset(data)


def test_support_set_validation():
    with pytest.raises(WblError, match="at least one contact must be active"):
        SupportSet(left_foot=False, right_foot=False)
    with pytest.raises(WblError, match=r"CoM position must be finite with shape \(3,\)"):
        CoMReference(np.zeros(2))


def test_trial_detects_foreign_contacts_and_falls():
    from wbl_mujoco.control import Trial

    trial = Trial()
    assert trial.data.ncon == 8 and trial.foreign_contacts() == []  # eight sole corners
    idx = trial.controller.index
    trial.data.qpos[idx.qpos_adr + 2] = 0.1  # initial state only: pelvis on the floor
    mujoco.mj_forward(trial.model, trial.data)
    touching = {a for a, _ in trial.foreign_contacts()}
    assert "robot/left_thigh" in touching
    result = trial.run(0.01, stop_on_fall=True)
    assert result.fell and result.time.size == 1


def test_phase_from_planner_reference():
    from types import SimpleNamespace

    from wbl_mujoco.control import phase_from_reference

    ref = SimpleNamespace(
        com_pos=np.array([0.1, 0.0, 0.9]), com_vel=np.zeros(3), com_acc=np.zeros(3),
        foot_pos=np.array([[0.0, 0.09, 0.0], [0.2, -0.09, 0.05]]),
        foot_vel=np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.1]]),
        hand_pos=np.zeros((2, 3)), hand_vel=np.zeros((2, 3)),
        contacts=(True, False, False, True),
    )
    phase = phase_from_reference(ref)
    assert phase.support == SupportSet(left_foot=True, right_foot=False, right_hand=True)
    assert phase.references.feet[0] is None
    np.testing.assert_allclose(phase.references.feet[1].velocity, [0.5, 0, 0.1, 0, 0, 0])
    assert phase.references.hands[1] is None and phase.references.hands[0] is not None
    later = SimpleNamespace(**{**vars(ref), "t": 0.001,
                               "foot_vel": ref.foot_vel + np.array([[0, 0, 0], [0.002, 0, 0]])})
    ref.t = 0.0
    accel = phase_from_reference(ref, next_ref=later)
    np.testing.assert_allclose(accel.references.feet[1].acceleration, [2.0, 0, 0, 0, 0, 0])
    with pytest.raises(WblError, match="lacks an attribute"):
        phase_from_reference(SimpleNamespace(contacts=(True,) * 4))


def test_heel_off_switches_a_lone_allowed_stance_foot_onto_its_toe_edge():
    """With a rule that any lean satisfies (margin 3 rad, lead 0) the lone stance foot goes on
    its toe edge only when its caller allows it; it stays there while it stays in the support
    and lands flat again after leaving it."""
    from wbl_mujoco.control import RIGHT_SUPPORT, ControllerGains
    from wbl_mujoco.control.contact import ToeContact

    model = flat_ground_model("robot/")
    ctl = WholeBodyController(model, gains=ControllerGains(heel_off_margin=3.0,
                                                           heel_off_lead=0.0))
    data = mujoco.MjData(model)
    data.qpos[ctl.index.qpos_slice] = ctl.index.home_qpos(model)
    data.qpos[model.joint("robot/waist_pitch").qposadr[0]] = 0.4  # the CoM ahead of the soles
    mujoco.mj_forward(model, data)
    ctl.reset(data)
    ctl.set_support(LEFT_SUPPORT)
    ctl.step(data)
    assert ctl.support.heel_off == (False, False)  # not allowed
    ctl.allow_heel_off((True, False))
    info = ctl.step(data)
    assert ctl.support.heel_off == (True, False) and ctl.support.feet == (True, False)
    (foot,) = [c for c in ctl.qp.contacts if c.name == "left_foot"]
    assert isinstance(foot, ToeContact) and foot.motion_dim == 5
    assert info.qp.ok
    ctl.set_support(DOUBLE_SUPPORT)  # the left foot stays down: still on its toes
    assert ctl.support.heel_off == (True, False)
    ctl.set_support(RIGHT_SUPPORT)  # lift-off
    assert ctl.support.heel_off == (False, False)
    ctl.set_support(DOUBLE_SUPPORT)  # touchdown: flat
    assert ctl.support.heel_off == (False, False)
    with pytest.raises(WblError):
        SupportSet(left_foot=False, right_foot=True, heel_off=(True, False))
