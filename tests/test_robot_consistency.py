"""MuJoCo and Pinocchio agree on the humanoid, through the one state mapping of robot/state.py.

The robot is attached with the prefix "robot/" after a free box and a pendulum, so its qpos/qvel
blocks do not start at 0 and the mapping must use the addresses found by name. Each check runs
at 12 seeded random configurations (base pose anywhere, any orientation, joints within their
ranges, random velocities) and compares to 1e-6.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbl_mujoco.robot import (
    HUMANOID_XML,
    NQ,
    NV,
    PinocchioRobot,
    RobotIndex,
    StateMap,
    build_pinocchio_model,
    copy_options,
)

TOL = 1e-6
SEEDS = range(12)


def _scene() -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    box = spec.worldbody.add_body(name="box", pos=[3, 0, 0.5])
    box.add_freejoint(name="box_free")
    box.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.1])
    pendulum = spec.worldbody.add_body(name="pendulum", pos=[-3, 0, 2])
    pendulum.add_joint(name="swing", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    pendulum.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1], pos=[0, 0, -1])
    robot = mujoco.MjSpec.from_file(str(HUMANOID_XML))
    copy_options(robot, spec)
    spec.attach(robot, prefix="robot/", frame=spec.worldbody.add_frame())
    return spec.compile()


@pytest.fixture(scope="module")
def setup() -> tuple[mujoco.MjModel, RobotIndex, StateMap, PinocchioRobot]:
    model = _scene()
    index = RobotIndex.from_model(model, "robot/")
    assert index.qpos_adr == 8 and index.qvel_adr == 7
    return model, index, StateMap.from_index(index), build_pinocchio_model()


def _random_state(
    model: mujoco.MjModel, index: RobotIndex, seed: int
) -> tuple[mujoco.MjData, np.ndarray, np.ndarray]:
    """Random MuJoCo state; returns data and the expected Pinocchio q (built independently)."""
    rng = np.random.default_rng(seed)
    data = mujoco.MjData(model)
    data.qpos[:] = rng.normal(size=model.nq)  # other bodies anywhere (their quats normalised)
    mujoco.mj_normalizeQuat(model, data.qpos)
    pos = rng.uniform(-2.0, 2.0, 3)
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    low = model.jnt_range[index.joint_ids, 0]
    high = model.jnt_range[index.joint_ids, 1]
    joints = rng.uniform(low, high)
    data.qpos[index.qpos_adr : index.qpos_adr + 3] = pos
    data.qpos[index.qpos_adr + 3 : index.qpos_adr + 7] = quat
    data.qpos[index.joint_qpos] = joints
    data.qvel[:] = rng.normal(scale=1.5, size=model.nv)
    data.ctrl[:] = rng.uniform(-50.0, 50.0, model.nu)
    mujoco.mj_forward(model, data)
    q_expected = np.concatenate([pos, quat[1:], quat[:1], joints])
    return data, q_expected, rng.normal(size=NV)


@pytest.mark.parametrize("seed", SEEDS)
def test_state_round_trip(setup, seed: int) -> None:
    model, index, state, robot = setup
    data, q_expected, v_pin = _random_state(model, index, seed)
    q, v = state.from_data(data)
    assert np.allclose(q, q_expected, atol=1e-12)
    assert np.allclose(state.q_to_mujoco(q), data.qpos[index.qpos_slice], atol=1e-12)
    assert np.allclose(state.v_to_mujoco(q, v), data.qvel[index.qvel_slice], atol=1e-12)
    assert np.allclose(state.v_to_pin(q, state.v_to_mujoco(q, v_pin)), v_pin, atol=1e-12)
    t = state.velocity_map(q)
    assert np.allclose(t @ t.T, np.eye(NV), atol=1e-12)
    assert np.allclose(t @ data.qvel[index.qvel_slice], v, atol=1e-12)
    # to_data writes only the robot's blocks
    other = mujoco.MjData(model)
    state.to_data(q, v, other)
    assert np.allclose(other.qpos[index.qpos_slice], data.qpos[index.qpos_slice], atol=1e-12)
    assert np.all(other.qpos[: index.qpos_adr] == model.qpos0[: index.qpos_adr])
    # Pinocchio's pelvis twist equals MuJoCo's pelvis velocity in the pelvis frame
    pdata = robot.model.createData()
    pin.forwardKinematics(robot.model, pdata, q, v)
    twist = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, index.root_body, twist, 1)
    pelvis_v = pdata.v[1]
    assert np.allclose(pelvis_v.linear, twist[3:], atol=TOL)
    assert np.allclose(pelvis_v.angular, twist[:3], atol=TOL)


def test_state_shape_errors(setup) -> None:
    from wbl_mujoco.exceptions import WblError

    _, _, state, _ = setup
    with pytest.raises(WblError, match=r"robot qpos has shape \(28,\); expected \(29,\)"):
        state.q_to_pin(np.zeros(NV))
    with pytest.raises(WblError, match=r"Pinocchio v has shape"):
        state.v_to_mujoco(np.r_[np.zeros(6), 1.0, np.zeros(NQ - 7)], np.zeros(NQ))


@pytest.mark.parametrize("seed", SEEDS)
def test_mass_com_matrix_bias(setup, seed: int) -> None:
    model, index, state, robot = setup
    data, _, _ = _random_state(model, index, seed)
    pm = robot.model
    pdata = pm.createData()
    q, v = state.from_data(data)
    assert pin.computeTotalMass(pm) == pytest.approx(model.body_subtreemass[index.root_body])
    com = pin.centerOfMass(pm, pdata, q)
    assert np.allclose(com, data.subtree_com[index.root_body], atol=TOL)
    t = state.velocity_map(q)
    # MuJoCo's M includes the armature; Pinocchio's crba adds model.armature (read from MJCF)
    assert np.allclose(
        pm.armature, state.v_to_pin(q, model.dof_armature[index.qvel_slice])[:], 1e-12
    )
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    m_mj = full[index.qvel_slice, index.qvel_slice]
    m_pin = pin.crba(pm, pdata, q)
    m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
    assert np.abs(m_mj - t.T @ m_pin @ t).max() < TOL
    # the robot does not couple with the box or pendulum in M
    assert np.abs(full[index.qvel_slice, : index.qvel_adr]).max() == 0.0
    # bias: qfrc_bias = T^T (h + M delta) (Coriolis, centrifugal, gravity; no passive forces)
    h = pin.nonLinearEffects(pm, pdata, q, v)
    bias = state.force_to_mujoco(q, h + m_pin @ state.acc_offset(q, v))
    assert np.abs(bias - data.qfrc_bias[index.qvel_slice]).max() < TOL
    assert np.allclose(
        state.force_to_pin(q, data.qfrc_bias[index.qvel_slice]),
        h + m_pin @ state.acc_offset(q, v),
        atol=TOL,
    )


@pytest.mark.parametrize("seed", SEEDS)
def test_forward_dynamics_through_acc_map(setup, seed: int) -> None:
    """MuJoCo's qacc, mapped to Pinocchio, satisfies Pinocchio's RNEA with MuJoCo's forces."""
    model, index, state, robot = setup
    data, _, _ = _random_state(model, index, seed)
    pm = robot.model
    pdata = pm.createData()
    q, v = state.from_data(data)
    s = index.qvel_slice
    qfrc = data.qfrc_actuator[s] + data.qfrc_passive[s] + data.qfrc_constraint[s]
    a = state.acc_to_pin(q, v, data.qacc[s])
    tau = pin.rnea(pm, pdata, q, v, a)  # includes armature * a
    assert np.abs(tau - state.force_to_pin(q, qfrc)).max() < 1e-5 * max(1.0, np.abs(tau).max())
    assert np.allclose(state.acc_to_mujoco(q, v, a), data.qacc[s], atol=1e-9)
    # actuator torques enter Pinocchio's joint rows in JOINT_NAMES order, unchanged
    assert np.allclose(
        state.force_to_pin(q, data.qfrc_actuator[s])[6:], data.ctrl[index.actuator_ids]
    )


@pytest.mark.parametrize("seed", SEEDS)
def test_sites_and_jacobians(setup, seed: int) -> None:
    model, index, state, robot = setup
    data, _, _ = _random_state(model, index, seed)
    pm = robot.model
    pdata = pm.createData()
    q, _ = state.from_data(data)
    t = state.velocity_map(q)
    pin.computeJointJacobians(pm, pdata, q)
    pin.updateFramePlacements(pm, pdata)
    frames = robot.sole_frames + robot.grasp_frames
    sites = tuple(index.sole_sites) + tuple(index.grasp_sites)
    for frame, site in zip(frames, sites, strict=True):
        placement = pdata.oMf[frame]
        assert np.allclose(placement.translation, data.site_xpos[site], atol=TOL)
        assert np.allclose(placement.rotation, data.site_xmat[site].reshape(3, 3), atol=TOL)
        jac = pin.getFrameJacobian(pm, pdata, frame, pin.LOCAL_WORLD_ALIGNED)
        jacp = np.zeros((3, model.nv))
        jacr = np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacp, jacr, int(site))
        j_mj = np.vstack([jacp, jacr])[:, index.qvel_slice]
        assert np.abs(j_mj - jac @ t).max() < TOL
        assert np.abs(np.vstack([jacp, jacr])[:, : index.qvel_adr]).max() == 0.0
