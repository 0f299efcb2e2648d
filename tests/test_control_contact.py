"""Contacts of the whole-body QP: force maps, friction pyramids, motion rows."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbl_mujoco.control.contact import PointContact, SurfaceContact, pyramid_rows
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.sole_corners import sole_corners
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import RobotIndex, StateMap, build_pinocchio_model, flat_ground_model

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@pytest.fixture(scope="module")
def setup():
    robot = build_pinocchio_model()
    model = flat_ground_model("robot/")
    corners = sole_corners(model, RobotIndex.from_model(model, "robot/"))
    return robot, model, corners


def _state(robot, seed=0):
    rng = np.random.default_rng(seed)
    q = pin.neutral(robot.model)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(-0.4, 0.4, size=robot.model.nv - 6)
    v = rng.normal(scale=0.5, size=robot.model.nv)
    kin = RobotKinematics(robot.model)
    kin.update(q, v)
    return kin


def test_corners_are_mujoco_contact_points(setup):
    robot, model, corners = setup
    data = mujoco.MjData(model)
    index = RobotIndex.from_model(model, "robot/")
    data.qpos[index.qpos_slice] = index.home_qpos(model)
    mujoco.mj_forward(model, data)
    for side in range(2):
        site = index.sole_sites[side]
        world = data.site_xpos[site] + (data.site_xmat[site].reshape(3, 3) @ corners[side].T).T
        np.testing.assert_allclose(world[:, 2], 0.0, atol=1e-6)  # home: corners on the floor
        geoms = data.geom_xpos[index.corner_geoms[side]]
        np.testing.assert_allclose(world[:, :2], geoms[:, :2], atol=1e-9)
    np.testing.assert_allclose(np.abs(corners[0][:, :2]), [[0.11, 0.045]] * 4, atol=1e-12)


def test_surface_force_map_equals_corner_jacobians(setup):
    robot, _, corners = setup
    kin = _state(robot)
    contact = SurfaceContact("left_foot", robot.sole_frames[0], corners[0])
    jc, _ = contact.motion_rows(kin.model, kin.data, kin.v)
    jf = contact.force_jacobian(kin.data, jc)
    f = np.random.default_rng(1).normal(size=12)
    pose = kin.frame_pose(contact.frame)
    expected = np.zeros(robot.model.nv)
    for i, c in enumerate(corners[0]):
        # point Jacobian of the corner: J_lin - [r]x J_ang, r = R c (world axes)
        r = pose.rotation @ c
        skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        jp = jc[:3] - skew @ jc[3:]
        expected += jp.T @ f[3 * i : 3 * i + 3]
    np.testing.assert_allclose(jf.T @ f, expected, atol=1e-10)
    np.testing.assert_allclose(
        contact.corner_positions(kin.data)[0], pose.translation + pose.rotation @ corners[0][0]
    )


def test_pyramid_accepts_inside_and_rejects_outside():
    c, lo, hi = pyramid_rows(np.array([0.0, 0.0, 1.0]), mu=0.8, fmin=1.0, fmax=100.0)
    mu_in = 0.8 / np.sqrt(2)

    def ok(f):
        r = c @ f
        return bool(np.all(r >= lo - 1e-12) and np.all(r <= hi + 1e-12))

    assert ok(np.array([0.0, 0.0, 50.0]))
    assert ok(np.array([mu_in * 50.0, -mu_in * 50.0, 50.0]))
    assert not ok(np.array([mu_in * 50.0 * 1.01, 0.0, 50.0]))
    assert not ok(np.array([0.0, 0.0, 0.5]))  # below fmin
    assert not ok(np.array([0.0, 0.0, 101.0]))  # above fmax
    assert not ok(np.array([0.0, 0.0, -5.0]))  # pulling


def test_tilted_normal_pyramid():
    n = np.array([0.0, np.sin(0.3), np.cos(0.3)])
    c, lo, hi = pyramid_rows(n, mu=0.5, fmin=0.0, fmax=1e3)
    r = c @ (40.0 * n)
    assert np.all(r >= lo) and np.all(r <= hi)
    np.testing.assert_allclose(r[4], 40.0)


def test_motion_rows_zero_for_resting_foot(setup):
    robot, model, corners = setup
    index = RobotIndex.from_model(model, "robot/")
    data = mujoco.MjData(model)
    data.qpos[index.qpos_slice] = index.home_qpos(model)
    q, v = StateMap.from_index(index).from_data(data)
    kin = RobotKinematics(robot.model)
    kin.update(q, v)
    contact = SurfaceContact("left_foot", robot.sole_frames[0], corners[0], kd=5.0)
    jc, rhs = contact.motion_rows(kin.model, kin.data, kin.v)
    assert jc.shape == (6, robot.model.nv)
    np.testing.assert_allclose(rhs, 0.0, atol=1e-12)  # at rest: no drift, no damping term


def test_point_contact_bounds_and_validation(setup):
    robot, _, corners = setup
    grasp = PointContact("left_hand", robot.grasp_frames[0], bilateral=True, fmax=300.0)
    c, lo, hi = grasp.force_inequalities()
    np.testing.assert_allclose(c, np.eye(3))
    np.testing.assert_allclose(lo, -300.0)
    push = PointContact("left_hand", robot.grasp_frames[0], bilateral=False, normal=(1, 0, 0))
    assert push.force_inequalities()[0].shape == (5, 3)
    assert push.normal_force(np.array([7.0, 1.0, 2.0])) == pytest.approx(7.0)
    with pytest.raises(WblError, match=r"corners must have shape \(k>=3, 3\)"):
        SurfaceContact("bad", robot.sole_frames[0], np.zeros((2, 3)))
    with pytest.raises(WblError, match="need mu > 0"):
        SurfaceContact("bad", robot.sole_frames[0], corners[0], mu=0.0)


def test_toe_contact_holds_the_toe_edge_and_frees_its_pitch(setup):
    """The 5 motion rows of a heel-off foot: the toe frame's origin and its roll and yaw stay
    put, the pitch about the edge does not enter; the forces act at the two toe corners."""
    from wbl_mujoco.control.contact import ToeContact
    from wbl_mujoco.control.sole_corners import toe_corners

    robot, model, _ = setup
    toes = toe_corners(model, RobotIndex.from_model(model, "robot/"))
    np.testing.assert_allclose(toes[0], [[0.0, -0.045, 0.0], [0.0, 0.045, 0.0]], atol=1e-12)
    kin = _state(robot, seed=3)
    contact = ToeContact("left_foot", robot.toe_frames[0], toes[0])
    assert contact.motion_dim == 5 and contact.force_dim == 6
    jc, rhs = contact.motion_rows(kin.model, kin.data, kin.v)
    j6 = pin.getFrameJacobian(kin.model, kin.data, robot.toe_frames[0], LWA)
    rot = kin.frame_pose(robot.toe_frames[0]).rotation
    np.testing.assert_allclose(jc[:3], j6[:3], atol=1e-12)
    np.testing.assert_allclose(jc[3], rot[:, 0] @ j6[3:], atol=1e-12)
    np.testing.assert_allclose(jc[4], rot[:, 2] @ j6[3:], atol=1e-12)
    # a velocity that pitches the foot about its toe edge satisfies every row
    pitch = np.linalg.lstsq(j6, np.concatenate([np.zeros(3), rot[:, 1]]), rcond=None)[0]
    np.testing.assert_allclose(jc @ pitch, 0.0, atol=1e-9)
    roll = np.linalg.lstsq(j6, np.concatenate([np.zeros(3), rot[:, 0]]), rcond=None)[0]
    assert abs((jc @ roll)[3]) > 0.5
    # the generalised force of the corner forces is that of the corner points
    f = np.random.default_rng(2).normal(size=6)
    jf = contact.force_jacobian(kin.data, jc)
    expected = np.zeros(robot.model.nv)
    for i, c in enumerate(toes[0]):
        r = rot @ c
        skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        expected += (j6[:3] - skew @ j6[3:]).T @ f[3 * i : 3 * i + 3]
    np.testing.assert_allclose(jf.T @ f, expected, atol=1e-10)
    with pytest.raises(WblError):
        ToeContact("left_foot", robot.toe_frames[0], toes[0][:1])


def test_heel_off_rule():
    from wbl_mujoco.control.heel_off import HeelOffRule

    rule = HeelOffRule(margin=0.05, lead=0.10)
    flat, sole = np.eye(3), np.zeros(3)
    ahead, over = np.array([0.2, 0.0, 0.7]), np.array([0.05, 0.0, 0.7])
    assert rule.lifts(-1.17, -1.2, sole, flat, ahead)
    assert not rule.lifts(-1.10, -1.2, sole, flat, ahead)  # ankle not at its limit
    assert not rule.lifts(-1.19, -1.2, sole, flat, over)  # the foot carries the CoM
    yawed = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # sole x = world y
    assert not rule.lifts(-1.19, -1.2, sole, yawed, ahead)
    assert not HeelOffRule(margin=0.0).lifts(-1.2, -1.2, sole, flat, ahead)
    with pytest.raises(WblError):
        HeelOffRule(lead=-0.1)


def test_swing_pitch_rule():
    from wbl_mujoco.control.swing_pitch import SwingPitchRule

    rule = SwingPitchRule(margin=0.1, share=0.1)
    assert rule.pitch_scale(-1.15, -1.2) == pytest.approx(0.1)  # at the limit: toe may drop
    assert rule.pitch_scale(-1.05, -1.2) == 1.0  # room left: the sole stays level
    assert SwingPitchRule(margin=0.0).pitch_scale(-1.2, -1.2) == 1.0  # off
    with pytest.raises(WblError):
        SwingPitchRule(share=1.5)
