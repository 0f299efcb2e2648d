"""QP motion tasks and the shared kinematics: Jacobians and drifts against finite differences."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbl_mujoco.control.kinematics import RobotKinematics
from wbl_mujoco.control.tasks import (
    AngularMomentumTask,
    ComTask,
    FrameTask,
    PostureTask,
    TargetNotSet,
)
from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import RobotIndex, StateMap, build_pinocchio_model, humanoid_xml

EPS = 1e-6


@pytest.fixture(scope="module")
def robot():
    return build_pinocchio_model()


def random_state(robot, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    model = robot.model
    q = pin.neutral(model)
    q[:3] = rng.normal(scale=0.3, size=3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(-0.4, 0.4, size=model.nv - 6)
    v = rng.normal(scale=0.8, size=model.nv)
    return q, v


def kin_at(robot, q, v) -> RobotKinematics:
    kin = RobotKinematics(robot.model)
    kin.update(q, v)
    return kin


def fd_jacobian(robot, q, fun) -> np.ndarray:
    """Columns d fun(q ⊕ ε e_i) / dε (fun returns a vector; rotation tasks handled by caller)."""
    base = fun(q)
    cols = []
    for i in range(robot.model.nv):
        dq = np.zeros(robot.model.nv)
        dq[i] = EPS
        cols.append((fun(pin.integrate(robot.model, q, dq)) - base) / EPS)
    return np.array(cols).T


def fd_drift(robot, q, v, task_velocity) -> np.ndarray:
    """d/dt of task_velocity(q(t), v) at constant Pinocchio v: the drift J̇ν."""
    qp = pin.integrate(robot.model, q, v * EPS)
    qm = pin.integrate(robot.model, q, -v * EPS)
    return (task_velocity(qp) - task_velocity(qm)) / (2 * EPS)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_com_jacobian_and_drift(robot, seed):
    q, v = random_state(robot, seed)
    kin = kin_at(robot, q, v)
    task = ComTask()

    def com(qq):
        return pin.centerOfMass(robot.model, robot.model.createData(), qq).copy()

    np.testing.assert_allclose(task.compute_jacobian(kin), fd_jacobian(robot, q, com), atol=1e-5)

    def com_vel(qq):
        return kin_at(robot, qq, v).com_velocity().copy()

    np.testing.assert_allclose(task.compute_drift(kin), fd_drift(robot, q, v, com_vel), atol=1e-5)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("frame", ["left_sole", "right_grasp", "torso"])
def test_frame_jacobian_and_drift(robot, seed, frame):
    q, v = random_state(robot, seed)
    fid = robot.frame_id(frame)
    kin = kin_at(robot, q, v)
    task = FrameTask(fid, frame)
    data = robot.model.createData()

    def pose(qq):
        pin.framesForwardKinematics(robot.model, data, qq)
        return data.oMf[fid].copy()

    p0 = pose(q)
    cols = []
    for i in range(robot.model.nv):
        dq = np.zeros(robot.model.nv)
        dq[i] = EPS
        p1 = pose(pin.integrate(robot.model, q, dq))
        lin = (p1.translation - p0.translation) / EPS
        ang = pin.log3(p1.rotation @ p0.rotation.T) / EPS
        cols.append(np.concatenate([lin, ang]))
    np.testing.assert_allclose(task.compute_jacobian(kin), np.array(cols).T, atol=1e-5)

    def frame_vel(qq):
        return kin_at(robot, qq, v).frame_velocity(fid).copy()

    np.testing.assert_allclose(task.compute_drift(kin), fd_drift(robot, q, v, frame_vel), atol=1e-4)


@pytest.mark.parametrize("seed", [0, 1])
def test_angular_momentum_matches_mujoco_and_drift(robot, seed):
    q, v = random_state(robot, seed)
    kin = kin_at(robot, q, v)
    task = AngularMomentumTask()
    # Independent check of L = A_g^ang ν: MuJoCo's subtree angular momentum about the CoM.
    model = mujoco.MjModel.from_xml_path(str(humanoid_xml()))
    sm = StateMap.from_index(RobotIndex.from_model(model, ""))
    data = mujoco.MjData(model)
    sm.to_data(q, v, data)
    mujoco.mj_forward(model, data)
    mujoco.mj_subtreeVel(model, data)
    root = sm.index.root_body
    np.testing.assert_allclose(
        task.compute_jacobian(kin) @ v, data.subtree_angmom[root], rtol=1e-6, atol=1e-8
    )

    def momentum(qq):
        return kin_at(robot, qq, v).centroidal_momentum()[3:6].copy()

    np.testing.assert_allclose(task.compute_drift(kin), fd_drift(robot, q, v, momentum), atol=1e-4)


def test_mass_matrix_and_bias_match_mujoco(robot):
    q, v = random_state(robot, 3)
    kin = kin_at(robot, q, v)
    model = mujoco.MjModel.from_xml_path(str(humanoid_xml()))
    sm = StateMap.from_index(RobotIndex.from_model(model, ""))
    data = mujoco.MjData(model)
    sm.to_data(q, v, data)
    mujoco.mj_forward(model, data)
    t = sm.velocity_map(q)
    m_mj = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, m_mj)
    np.testing.assert_allclose(t.T @ kin.mass_matrix @ t, m_mj, atol=1e-8)
    # MuJoCo: qfrc_bias - qfrc_passive (damping) = T^T (h + D v + M δ); here bias = h + D v.
    delta = sm.acc_offset(q, v)
    expected = data.qfrc_bias - data.qfrc_passive
    np.testing.assert_allclose(
        t.T @ (kin.bias + kin.mass_matrix @ delta), expected, rtol=1e-8, atol=1e-8
    )


def test_errors_and_targets(robot):
    q, v = random_state(robot, 4)
    kin = kin_at(robot, q, v)
    com = ComTask()
    with pytest.raises(TargetNotSet, match="task 'com': target not set"):
        com.compute_error(kin)
    com.set_target(kin.com + np.array([0.01, -0.02, 0.03]))
    np.testing.assert_allclose(com.compute_error(kin), [0.01, -0.02, 0.03], atol=1e-12)
    frame = FrameTask(robot.torso_frame, "torso", mask=(0, 0, 0, 1, 1, 1))
    frame.set_target_from_kinematics(kin)
    np.testing.assert_allclose(frame.compute_error(kin), 0.0, atol=1e-12)
    assert frame.compute_jacobian(kin).shape == (3, robot.model.nv)
    rot = pin.utils.rpyToMatrix(0.0, 0.0, 0.1) @ kin.frame_pose(robot.torso_frame).rotation
    frame.set_target(np.zeros(3), rot)
    np.testing.assert_allclose(frame.compute_error(kin), [0.0, 0.0, 0.1], atol=1e-9)
    posture = PostureTask(robot.model.nv)
    posture.set_target(q[7:] + 0.1)
    np.testing.assert_allclose(posture.compute_error(kin), 0.1, atol=1e-12)
    a, b, w = posture.compute_qp_objective(kin)
    np.testing.assert_allclose(a @ np.concatenate([np.zeros(6), b]), b)
    with pytest.raises(WblError, match="weight must be finite and >= 0"):
        ComTask(weight=-1.0)
    with pytest.raises(WblError, match=r"posture position has shape \(3,\); expected \(22,\)"):
        posture.set_target(np.zeros(3))


def test_com_feedback_limit_saturates_the_pd_not_the_reference(robot):
    q, v = random_state(robot, 5)
    kin = kin_at(robot, q, v)
    com = ComTask(kp=100.0, kd=20.0)
    acc_ref = np.array([0.5, -0.3, 0.2])
    com.set_target(kin.com + np.array([0.1, -0.1, 0.05]), kin.com_velocity(), acc_ref)
    free = com.desired_acceleration(kin)
    np.testing.assert_allclose(free - acc_ref, [10.0, -10.0, 5.0], atol=1e-9)
    com.set_feedback_limit((np.inf, 4.0, np.inf))
    np.testing.assert_allclose(com.desired_acceleration(kin) - acc_ref, [10.0, -4.0, 5.0],
                               atol=1e-9)
    com.set_feedback_limit(2.0)
    np.testing.assert_allclose(com.desired_acceleration(kin) - acc_ref, [2.0, -2.0, 2.0],
                               atol=1e-9)
    with pytest.raises(WblError, match="CoM feedback limit must be > 0"):
        com.set_feedback_limit((1.0, 0.0, 1.0))
