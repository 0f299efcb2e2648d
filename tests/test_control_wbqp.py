"""The whole-body QP on static problems: dynamics consistency, bounds, fallback, warm start."""

from __future__ import annotations

import logging

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbl_mujoco.control.contact import SurfaceContact
from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.sole_corners import sole_corners
from wbl_mujoco.control.tasks import AngularMomentumTask, ComTask, FrameTask, PostureTask
from wbl_mujoco.control.wbqp import WholeBodyQP
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import RobotIndex, StateMap, build_pinocchio_model, flat_ground_model


@pytest.fixture(scope="module")
def setup():
    robot = build_pinocchio_model()
    model = flat_ground_model("robot/")
    index = RobotIndex.from_model(model, "robot/")
    data = mujoco.MjData(model)
    data.qpos[index.qpos_slice] = index.home_qpos(model)
    q, v = StateMap.from_index(index).from_data(data)
    v = v + np.random.default_rng(0).normal(scale=0.05, size=v.size)
    kin = RobotKinematics(robot.model)
    kin.update(q, v)
    corners = sole_corners(model, index)
    return robot, index, kin, corners


def _feet(robot, corners, **kw):
    return [
        SurfaceContact(n, robot.sole_frames[i], corners[i], **kw)
        for i, n in enumerate(("left_foot", "right_foot"))
    ]


def _tasks(robot, kin, com_offset=(0.0, 0.0, 0.0)):
    com = ComTask(10.0)
    com.set_target(kin.com + np.asarray(com_offset))
    torso = FrameTask(robot.torso_frame, "torso", 2.0, mask=(0, 0, 0, 1, 1, 1))
    torso.set_target_from_kinematics(kin)
    posture = PostureTask(robot.model.nv, 0.05)
    posture.set_target(kin.q[7:])
    return [com, AngularMomentumTask(), torso, posture]


def test_dimensions(setup):
    robot, index, kin, corners = setup
    qp = WholeBodyQP(robot.model.nv, _feet(robot, corners), index.ctrl_low, index.ctrl_high)
    assert (qp.n, qp.n_eq, qp.n_in) == (28 + 24, 6 + 12, 40 + 22)
    single = WholeBodyQP(robot.model.nv, _feet(robot, corners)[:1], index.ctrl_low,
                         index.ctrl_high)
    assert (single.n, single.n_eq, single.n_in) == (28 + 12, 6 + 6, 20 + 22)
    with pytest.raises(WblError, match="duplicate contact names"):
        WholeBodyQP(robot.model.nv, _feet(robot, corners)[:1] * 2, index.ctrl_low,
                    index.ctrl_high)


def test_solution_satisfies_dynamics_contacts_and_cones(setup):
    robot, index, kin, corners = setup
    feet = _feet(robot, corners, mu=0.7, fmin=2.0)
    qp = WholeBodyQP(robot.model.nv, feet, index.ctrl_low, index.ctrl_high)
    qp.set_force_reference(kin.mass)
    res = qp.solve(kin, _tasks(robot, kin, (0.02, 0.01, -0.01)))
    assert res.ok and res.fallback is None, res.status
    f = np.concatenate([res.forces["left_foot"], res.forces["right_foot"]])
    jf = np.vstack([c.force_jacobian(kin.data, c.motion_rows(kin.model, kin.data, kin.v)[0])
                    for c in feet])
    gen = np.concatenate([np.zeros(6), res.tau]) + jf.T @ f
    np.testing.assert_allclose(kin.mass_matrix @ res.dv + kin.bias, gen, atol=1e-4)
    for c in feet:
        jc, rhs = c.motion_rows(kin.model, kin.data, kin.v)
        np.testing.assert_allclose(jc @ res.dv, rhs, atol=1e-5)
        cf, lo, hi = c.force_inequalities()
        r = cf @ res.forces[c.name]
        assert np.all(r >= lo - 1e-4) and np.all(r <= hi + 1e-4)
    assert np.all(res.tau >= index.ctrl_low - 1e-4) and np.all(res.tau <= index.ctrl_high + 1e-4)
    # Newton: total vertical force = m (g + c̈_z) with c̈ the solution's CoM acceleration.
    ddc = kin.com_jacobian() @ res.dv + kin.com_drift()
    fz = sum(c.normal_force(res.forces[c.name]) for c in feet)
    assert fz == pytest.approx(kin.mass * (9.81 + ddc[2]), rel=1e-3)


def test_torque_limits_bind(setup):
    robot, index, kin, corners = setup
    feet = _feet(robot, corners)
    free = WholeBodyQP(robot.model.nv, feet, index.ctrl_low, index.ctrl_high)
    tasks = _tasks(robot, kin, (0.03, 0.0, 0.0))
    tau_free = free.solve(kin, tasks).tau
    knee = 3  # left_knee in JOINT_NAMES order
    limit = abs(tau_free[knee]) - 5.0
    assert limit > 0
    low, high = index.ctrl_low.copy(), index.ctrl_high.copy()
    low[knee], high[knee] = -limit, limit
    res = WholeBodyQP(robot.model.nv, feet, low, high).solve(kin, tasks)
    assert res.ok
    assert abs(res.tau[knee]) <= limit + 1e-3
    assert abs(res.tau[knee]) == pytest.approx(limit, abs=1e-2)  # the bound is active


def test_torque_infeasible_problem_is_relaxed(setup, caplog):
    robot, index, kin, corners = setup
    # 8 corners x >= 500 N >> m g while joint torques are capped at 1 N m: infeasible; the
    # relaxed problem (no torque bounds) is solvable.
    feet = _feet(robot, corners, fmin=500.0, fmax=600.0)
    tiny = np.ones(robot.model.nv - 6)
    qp = WholeBodyQP(robot.model.nv, feet, -tiny, tiny)
    with caplog.at_level(logging.WARNING, logger="wbl_mujoco.control.wbqp"):
        res = qp.solve(kin, _tasks(robot, kin))
    assert not res.ok
    assert res.fallback == "relaxed (no torque or joint-limit bounds)"
    assert np.max(np.abs(res.tau)) > 1.0  # the relaxed torques leave the bounds
    assert all(c.normal_force(res.forces[c.name]) >= 4 * 500.0 - 1e-3 for c in feet)
    assert qp.failures == 1 and qp.relaxed == 1 and qp.solves == 1
    assert "whole-body QP" in caplog.text and "failed" in caplog.text


def test_contradictory_problem_gets_closest_feasible_point(setup):
    robot, index, kin, corners = setup
    # the same sole twice with different contact damping: J v_dot = r1 and = r2, r1 != r2
    a = SurfaceContact("a", robot.sole_frames[0], corners[0], kd=0.0)
    b = SurfaceContact("b", robot.sole_frames[0], corners[0], kd=50.0)
    qp = WholeBodyQP(robot.model.nv, [a, b], index.ctrl_low, index.ctrl_high)
    res = qp.solve(kin, _tasks(robot, kin))  # must not raise
    assert not res.ok
    assert res.fallback == "relaxed (closest primal-feasible, no torque/joint bounds)"
    ja, ra = a.motion_rows(kin.model, kin.data, kin.v)
    _, rb = b.motion_rows(kin.model, kin.data, kin.v)
    # the compromise lies between the two contradictory targets
    assert np.linalg.norm(ja @ res.dv - ra) < np.linalg.norm(ra - rb)
    assert qp.failures == 1 and qp.relaxed == 1


def test_unsolvable_state_falls_back_to_previous_torques(setup):
    robot, index, _, corners = setup
    bad = RobotKinematics(robot.model)
    q = pin.neutral(robot.model)
    bad.update(q, np.full(robot.model.nv, np.nan))  # a corrupted state estimate
    qp = WholeBodyQP(robot.model.nv, _feet(robot, corners), index.ctrl_low, index.ctrl_high)
    previous = np.linspace(-1.0, 1.0, robot.model.nv - 6)
    qp.set_previous_torques(previous)
    com = ComTask()
    com.set_target(np.zeros(3))
    res = qp.solve(bad, [com])  # must not raise
    assert not res.ok and res.fallback == "previous torques"
    np.testing.assert_array_equal(res.tau, previous)
    assert qp.failures == 1 and qp.relaxed == 0


def test_joint_limit_box(setup):
    robot, index, kin, corners = setup
    low = np.array(robot.model.lowerPositionLimit[7:])
    high = np.array(robot.model.upperPositionLimit[7:])
    knee = 3
    # an upper knee limit 1 cm below the current angle: the knee must decelerate hard
    high_tight = high.copy()
    high_tight[knee] = kin.q[7 + knee] - 1e-2
    tasks = _tasks(robot, kin)
    tasks[3].set_target(kin.q[7:] + 0.2)  # posture pulls every joint up by 0.2 rad
    free = WholeBodyQP(robot.model.nv, _feet(robot, corners), index.ctrl_low, index.ctrl_high,
                       joint_limits=(low, high))
    box = WholeBodyQP(robot.model.nv, _feet(robot, corners), index.ctrl_low, index.ctrl_high,
                      joint_limits=(low, high_tight), limit_horizon=0.05)
    r_free, r_box = free.solve(kin, tasks), box.solve(kin, tasks)
    assert r_free.ok and r_box.ok
    qd = kin.v[6 + knee]
    bound = 2.0 * (high_tight[knee] - kin.q[7 + knee] - qd * 0.05) / 0.05**2
    assert r_box.dv[6 + knee] <= bound + 1e-3
    assert r_free.dv[6 + knee] > bound + 1.0  # without the tight limit it would exceed it


def test_warm_start_needs_fewer_iterations(setup):
    robot, index, kin, corners = setup
    qp = WholeBodyQP(robot.model.nv, _feet(robot, corners), index.ctrl_low, index.ctrl_high)
    qp.set_force_reference(kin.mass)
    tasks = _tasks(robot, kin, (0.01, 0.0, 0.0))
    first = qp.solve(kin, tasks)
    second = qp.solve(kin, tasks)
    assert first.ok and second.ok
    assert second.iterations <= first.iterations
    np.testing.assert_allclose(second.tau, first.tau, atol=1e-3)


def test_joint_acceleration_bounds():
    from wbl_mujoco.control.joint_limits import joint_acceleration_bounds

    q_min, q_max = np.array([-1.0, 0.0]), np.array([1.0, 2.6])
    lo, hi = joint_acceleration_bounds(np.array([0.0, -0.05]), np.zeros(2), q_min, q_max,
                                       0.1, 1e3)
    np.testing.assert_allclose(lo[0], -hi[0])  # centred at rest: symmetric
    np.testing.assert_allclose(lo[0], 2.0 * -1.0 / 0.01)
    assert lo[1] > 0.0 and lo[1] <= hi[1]  # below its range: pushed back up
    # stopping from the bound: q + qd T + a T²/2 lands exactly on q_max
    q, qd, horizon = np.array([0.5, 1.0]), np.array([2.0, 0.0]), 0.2
    _, hi = joint_acceleration_bounds(q, qd, q_min, q_max, horizon, 1e3)
    np.testing.assert_allclose(q + qd * horizon + 0.5 * hi * horizon**2, q_max)


def test_joint_limit_braking_is_softened_before_relaxing(setup, monkeypatch):
    """Arms 3 cm past their upper limits with 3 N m arm torques: braking back within a 0.02 s
    horizon needs more torque than the arms have, a 2x or 4x longer horizon does not. The
    cascade keeps every constraint and lengthens the horizon (``softened``), no failure; with
    that retry disabled it drops the joint-limit box and keeps the torque bounds
    (``unboxed``), no failure; with both disabled the same problem is a failure (the relaxed
    fallback)."""
    from wbl_mujoco.control import wbqp
    from wbl_mujoco.control.joint_limits import joint_acceleration_bounds
    from wbl_mujoco.robot.model import JOINT_NAMES

    robot, index, kin, corners = setup
    arms = np.array([i for i, n in enumerate(JOINT_NAMES) if "shoulder" in n or "elbow" in n])
    low = np.array(robot.model.lowerPositionLimit[7:])
    high = np.array(robot.model.upperPositionLimit[7:])
    high[arms] = kin.q[7 + arms] - 0.03
    tau_lo, tau_hi = index.ctrl_low.copy(), index.ctrl_high.copy()
    tau_lo[arms], tau_hi[arms] = -3.0, 3.0

    def make() -> WholeBodyQP:
        return WholeBodyQP(robot.model.nv, _feet(robot, corners), tau_lo, tau_hi,
                           joint_limits=(low, high), limit_horizon=0.02)

    qp = make()
    res = qp.solve(kin, _tasks(robot, kin))
    assert res.ok and res.fallback is None
    assert qp.softened == 1 and qp.failures == 0
    assert np.all(np.abs(res.tau[arms]) <= 3.0 + 1e-3)  # the torque limits still hold
    lo, hi = joint_acceleration_bounds(kin.q[7:], kin.v[6:], low, high, 0.08,
                                       qp.max_joint_acc)
    assert np.all(res.dv[6:][arms] <= hi[arms] + 1e-3)  # and the (gentler) braking
    monkeypatch.setattr(wbqp, "_SOFTEN_FACTORS", ())
    unboxed = make()
    res = unboxed.solve(kin, _tasks(robot, kin))
    assert res.ok and res.fallback == "no joint-limit box"
    assert unboxed.unboxed == 1 and unboxed.failures == 0
    assert np.all(np.abs(res.tau[arms]) <= 3.0 + 1e-3)  # the torque limits still hold
    monkeypatch.setattr(WholeBodyQP, "_drop_box", lambda self: (False, "disabled", 0))
    strict = make()
    assert not strict.solve(kin, _tasks(robot, kin)).ok and strict.failures == 1


def _corner_normals(res, feet) -> np.ndarray:
    return np.concatenate([res.forces[c.name].reshape(-1, 3) @ c.normal for c in feet])


def test_corner_floor_presses_every_sole_corner(setup):
    """set_corner_fmin raises the least normal force of every sole corner (a stop's closed foot
    kept pressed) and None restores each contact's own floor."""
    robot, index, kin, corners = setup
    feet = _feet(robot, corners, mu=0.7, fmin=2.0)
    qp = WholeBodyQP(robot.model.nv, feet, index.ctrl_low, index.ctrl_high)
    qp.set_force_reference(kin.mass)
    tasks = _tasks(robot, kin, (0.0, 0.06, 0.0))
    free = _corner_normals(qp.solve(kin, tasks), feet)
    assert free.min() < 20.0, free
    qp.set_corner_fmin(40.0)
    res = qp.solve(kin, tasks)
    assert res.ok and res.fallback is None, res.status
    pressed = _corner_normals(res, feet)
    assert pressed.min() >= 40.0 - 1e-3, pressed
    assert pressed.sum() == pytest.approx(free.sum(), rel=0.05)  # the same weight, spread
    qp.set_corner_fmin(None)  # the contacts' own bounds again (the warm start may stay put)
    own = np.concatenate([c.force_inequalities()[1] for c in feet])
    np.testing.assert_array_equal(qp._l[:own.size], own)


def test_push_pyramid_turns_to_the_sensed_normal(setup):
    """set_contact_normal rewrites a unilateral hand contact's pyramid rows in place: with a
    30 N normal floor the solution's hand force leans on the new normal (a rail's shoulder,
    here a wall facing +y), not on the nominal +z."""
    from wbl_mujoco.control.contact import PointContact

    robot, index, kin, corners = setup
    push = PointContact("left_hand", robot.grasp_frames[0], bilateral=False, mu=0.7,
                        fmin=30.0, fmax=300.0)
    qp = WholeBodyQP(robot.model.nv, [*_feet(robot, corners, mu=0.7), push], index.ctrl_low,
                     index.ctrl_high)
    qp.set_force_reference(kin.mass)
    tasks = _tasks(robot, kin)
    top = qp.solve(kin, tasks).forces["left_hand"]
    assert top[2] >= 30.0 - 1e-3 and abs(top[1]) <= 0.7 / np.sqrt(2) * top[2] + 1e-3
    qp.set_contact_normal("left_hand", (0.0, 2.0, 0.0))  # normalised by the contact
    np.testing.assert_allclose(push.normal, [0.0, 1.0, 0.0])
    res = qp.solve(kin, tasks)
    assert res.ok and res.fallback is None, res.status
    wall = res.forces["left_hand"]
    assert wall[1] >= 30.0 - 1e-3 and abs(wall[2]) <= 0.7 / np.sqrt(2) * wall[1] + 1e-3, wall
    with pytest.raises(WblError, match="no point contact 'right_hand'"):
        qp.set_contact_normal("right_hand", (0.0, 0.0, 1.0))
    with pytest.raises(WblError, match="finite nonzero"):
        qp.set_contact_normal("left_hand", (0.0, 0.0, 0.0))
    grasp = PointContact("right_hand", robot.grasp_frames[1], bilateral=True)
    with pytest.raises(WblError, match="bilateral contact has no normal"):
        grasp.set_normal((0.0, 0.0, 1.0))
