"""The mink reference layer: convergence to task targets, feet held, legs kept apart."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wbl_mujoco.control.ik import LEG_COLLISION_GEOMS, ReferenceIK
from wbl_mujoco.control.references import CoMReference, FrameReference, TaskReferences
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import SOLE_SITES


@pytest.fixture()
def ik():
    layer = ReferenceIK()
    q_home = layer.state_map.q_to_pin(layer.configuration.q)
    layer.reset(q_home)
    return layer


def _site(ik, name):
    data = ik.configuration.data
    sid = mujoco.mj_name2id(ik.model, mujoco.mjtObj.mjOBJ_SITE, name)
    return data.site_xpos[sid].copy(), data.site_xmat[sid].reshape(3, 3).copy()


def _com(ik):
    return ik.configuration.data.subtree_com[1].copy()


def test_com_shift_converges_and_feet_stay(ik):
    feet = tuple(_site(ik, s) for s in SOLE_SITES)
    target = _com(ik) + np.array([0.0, 0.04, -0.02])
    refs = TaskReferences(com=CoMReference(target))
    for _ in range(60):
        jref = ik.update(refs, feet, np.eye(3), 0.01)
    assert np.linalg.norm(_com(ik) - target) < 2e-3
    for side, name in enumerate(SOLE_SITES):
        np.testing.assert_allclose(_site(ik, name)[0], feet[side][0], atol=1e-3)
    assert jref.q.shape == (29,) and jref.v.shape == (28,)
    assert np.linalg.norm(jref.q[3:7]) == pytest.approx(1.0)
    np.testing.assert_allclose(ik.state_map.q_to_mujoco(jref.q), ik.configuration.q, atol=1e-12)
    assert ik.failures == 0


def test_velocity_reference_is_finite_difference(ik):
    feet = tuple(_site(ik, s) for s in SOLE_SITES)
    refs = TaskReferences(com=CoMReference(_com(ik) + np.array([0.02, 0.0, 0.0])))
    q0 = ik.state_map.q_to_pin(ik.configuration.q)
    jref = ik.update(refs, feet, np.eye(3), 0.01)
    # joints: q1 = q0 + v dt
    np.testing.assert_allclose(jref.q[7:], q0[7:] + 0.01 * jref.v[6:], atol=1e-9)
    assert np.any(np.abs(jref.v[6:]) > 1e-3)


def test_legs_kept_apart(ik):
    left, right = (_site(ik, s) for s in SOLE_SITES)
    # ask the right sole to go onto the left sole: the collision limit must stop it
    crossing = FrameReference(left[0] + np.array([0.0, 0.0, 0.05]))
    refs = TaskReferences(com=CoMReference(_com(ik)), feet=(None, crossing))
    for _ in range(80):
        ik.update(refs, (left, right), np.eye(3), 0.01)
    model, data = ik.model, ik.configuration.data
    mujoco.mj_forward(model, data)
    fromto = np.zeros(6)
    dmin = np.inf
    for a in LEG_COLLISION_GEOMS:
        for b in LEG_COLLISION_GEOMS:
            ga = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"left_{a}")
            gb = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"right_{b}")
            dmin = min(dmin, mujoco.mj_geomDistance(model, data, ga, gb, 0.5, fromto))
    assert dmin > 0.01
    # and it did move toward the target (the task was not simply ignored)
    assert _site(ik, SOLE_SITES[1])[0][1] > right[0][1] + 0.02


def test_bad_step(ik):
    feet = tuple(_site(ik, s) for s in SOLE_SITES)
    with pytest.raises(WblError, match="IK step dt must be > 0"):
        ik.update(TaskReferences(com=CoMReference(_com(ik))), feet, np.eye(3), 0.0)


def test_hand_kept_clear_of_obstacle():
    from wbl_mujoco.control.ik import BoxObstacle

    probe = ReferenceIK()
    hand0 = _site(probe, "right_grasp")[0]
    # a thin wall 10 cm in front of the right hand; ask the hand to go 20 cm through it
    wall = BoxObstacle("wall", (hand0[0] + 0.10, hand0[1], hand0[2]), (0.01, 0.3, 0.3))
    ik = ReferenceIK(obstacles=[wall])
    ik.reset(ik.state_map.q_to_pin(ik.configuration.q))
    feet = tuple(_site(ik, s) for s in SOLE_SITES)
    target = FrameReference(hand0 + np.array([0.20, 0.0, 0.0]))
    refs = TaskReferences(com=CoMReference(_com(ik)), hands=(None, target))
    for _ in range(80):
        ik.update(refs, feet, np.eye(3), 0.01)
    model, data = ik.model, ik.configuration.data
    wall_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "wall")
    hand_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "right_hand")
    dist = mujoco.mj_geomDistance(model, data, hand_id, wall_id, 0.5, np.zeros(6))
    assert dist > 0.005
    assert _site(ik, "right_grasp")[0][0] > hand0[0] + 0.02  # it moved toward the wall
    with pytest.raises(WblError, match="half sizes must be > 0"):
        ReferenceIK(obstacles=[BoxObstacle("bad", (0, 0, 0), (0.0, 1.0, 1.0))])


def test_solver_validation_and_failure_fallback(ik, monkeypatch, caplog):
    import mink

    with pytest.raises(WblError, match="IK solver 'nope' is not installed; available: .*daqp"):
        ReferenceIK(solver="nope")
    feet = tuple(_site(ik, s) for s in SOLE_SITES)
    refs = TaskReferences(com=CoMReference(_com(ik) + np.array([0.0, 0.03, 0.0])))
    q_before = ik.configuration.q.copy()

    def fail(*args, **kwargs):
        raise mink.NoSolutionFound("daqp")

    monkeypatch.setattr(mink, "solve_ik", fail)
    jref = ik.update(refs, feet, np.eye(3), 0.01)  # must not raise
    assert ik.failures == 1
    np.testing.assert_allclose(ik.configuration.q, q_before)
    np.testing.assert_allclose(jref.v, 0.0)
    assert "mink IK step failed" in caplog.text
