"""Physics sanity of the humanoid on flat ground (2 s at 1 kHz, about 0.1 s wall time each).

The robot moves only by ``data.ctrl`` (clipped to ctrlrange) and contact forces; qpos/qvel are
written only to set the initial state from the ``home`` keyframe.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbl_mujoco.robot import (
    JOINT_NAMES,
    SIDES,
    PinocchioRobot,
    RobotIndex,
    StateMap,
    build_pinocchio_model,
    flat_ground_model,
    flat_ground_spec,
)

DURATION = 2.0  # [s]


@pytest.fixture(scope="module")
def setup() -> tuple[mujoco.MjModel, RobotIndex, StateMap, PinocchioRobot]:
    model = flat_ground_model("robot/")
    index = RobotIndex.from_model(model, "robot/")
    return model, index, StateMap.from_index(index), build_pinocchio_model()


def _static_feedforward(
    robot: PinocchioRobot, q: np.ndarray, frames: tuple[int, ...], rows: int
) -> np.ndarray:
    """Joint torques [N m] holding configuration q statically, supported at ``frames``.

    Solves the floating-base rows g_b(q) = J_b(q)ᵀ f in the least-squares, minimum-norm sense
    for the support forces f (world-aligned, the first ``rows`` Jacobian rows per frame: 6 for a
    sole wrench, 3 for a point force at a grasp), then τ = g_j(q) − J_j(q)ᵀ f for the joints.
    """
    pdata = robot.model.createData()
    gravity = pin.computeGeneralizedGravity(robot.model, pdata, q)
    pin.computeJointJacobians(robot.model, pdata, q)
    pin.updateFramePlacements(robot.model, pdata)
    jac = np.vstack(
        [
            pin.getFrameJacobian(robot.model, pdata, f, pin.LOCAL_WORLD_ALIGNED)[:rows]
            for f in frames
        ]
    )
    force = np.linalg.lstsq(jac[:, :6].T, gravity[:6], rcond=None)[0]
    return gravity[6:] - jac[:, 6:].T @ force


def _standing_feedforward(robot: PinocchioRobot, q: np.ndarray) -> np.ndarray:
    return _static_feedforward(robot, q, robot.sole_frames, 6)


KP = np.where(np.arange(len(JOINT_NAMES)) < 14, 300.0, 100.0)  # legs+waist, arms [N m/rad]
KD = np.where(np.arange(len(JOINT_NAMES)) < 14, 10.0, 3.0)  # [N m s/rad]


def _simulate(model, index, torque_fn) -> dict[str, float]:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, index.home_key)
    mujoco.mj_forward(model, data)
    z0 = float(data.qpos[index.qpos_adr + 2])
    xy0 = data.qpos[index.qpos_adr : index.qpos_adr + 2].copy()
    feet0 = data.site_xpos[index.sole_sites].copy()
    corners = set(index.corner_geoms.ravel().tolist())
    worst_depth = 0.0
    non_corner = 0
    tilt = 0.0
    for _ in range(int(round(DURATION / model.opt.timestep))):
        if torque_fn is not None:
            index.write_ctrl(data, torque_fn(data))
        mujoco.mj_step(model, data)
        torso_z = data.xmat[index.torso_body].reshape(3, 3)[:, 2]
        tilt = max(tilt, float(np.arccos(np.clip(torso_z[2], -1.0, 1.0))))
        for c in data.contact[: data.ncon]:
            worst_depth = max(worst_depth, -float(c.dist))
            if not ({int(c.geom[0]), int(c.geom[1])} & corners):
                non_corner += 1
    return {
        "drop": z0 - float(data.qpos[index.qpos_adr + 2]),
        "xy_drift": float(np.linalg.norm(data.qpos[index.qpos_adr : index.qpos_adr + 2] - xy0)),
        "feet_slip": float(np.abs(data.site_xpos[index.sole_sites] - feet0).max()),
        "tilt": tilt,
        "depth": worst_depth,
        "non_corner": non_corner,
        "ctrl_max": float(np.abs(data.ctrl).max()),
    }


def test_zero_torque_collapses(setup) -> None:
    model, index, _, _ = setup
    result = _simulate(model, index, lambda data: np.zeros(len(index.actuator_ids)))
    assert result["drop"] > 0.2


def test_joint_pd_holds_home(setup) -> None:
    model, index, state, robot = setup
    home_qpos = model.key_qpos[index.home_key]
    q_home = state.q_to_pin(home_qpos[index.qpos_slice])
    joints_home = q_home[7:]
    feedforward = _standing_feedforward(robot, q_home)

    def torque(data: mujoco.MjData) -> np.ndarray:
        q, v = state.from_data(data)
        return feedforward + KP * (joints_home - q[7:]) - KD * v[6:]

    result = _simulate(model, index, torque)
    assert abs(result["drop"]) < 0.02
    assert result["xy_drift"] < 0.01
    assert result["feet_slip"] < 1e-3
    assert result["tilt"] < 0.05
    assert result["depth"] < 1e-3  # stiff feet: corners sink less than 1 mm
    assert result["non_corner"] == 0  # only the sole corners touch the floor
    assert result["ctrl_max"] <= index.ctrl_high.max()


def test_feedforward_alone_is_not_enough_without_feedback(setup) -> None:
    """The PD test is meaningful: the static feedforward alone does not hold the robot."""
    model, index, state, robot = setup
    q_home = state.q_to_pin(model.key_qpos[index.home_key][index.qpos_slice])
    feedforward = _standing_feedforward(robot, q_home)
    result = _simulate(model, index, lambda data: feedforward)
    assert result["drop"] > 0.05 or result["tilt"] > 0.2


def test_arms_carry_the_robot_hanging_from_two_handles() -> None:
    """Arms straight up, grasp sites tied to two fixed handles by ``connect`` equalities, feet
    0.15 m above the floor: a joint PD with static feedforward holds the hanging posture with
    torques far inside the limits (the arms carry the whole weight through the equalities)."""
    spec = flat_ground_spec("robot/")
    probe = spec.compile()
    index = RobotIndex.from_model(probe, "robot/")
    data = mujoco.MjData(probe)
    mujoco.mj_resetDataKeyframe(probe, data, index.home_key)
    joint = {n: i for i, n in enumerate(JOINT_NAMES)}
    for side in SIDES:
        data.qpos[index.joint_qpos[joint[f"{side}_shoulder_pitch"]]] = -np.pi
        data.qpos[index.joint_qpos[joint[f"{side}_shoulder_roll"]]] = 0.0
        data.qpos[index.joint_qpos[joint[f"{side}_elbow"]]] = -0.1
    data.qpos[index.qpos_adr + 2] += 0.15
    mujoco.mj_kinematics(probe, data)
    qpos_hang = data.qpos.copy()
    for k, side in enumerate(SIDES):
        handle = spec.worldbody.add_body(
            name=f"handle_{side}", pos=data.site_xpos[index.grasp_sites[k]].tolist()
        )
        handle.add_site(name=f"handle_{side}")
        spec.add_equality(
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            name1=f"robot/{side}_grasp",
            name2=f"handle_{side}",
        )
    model = spec.compile()
    index = RobotIndex.from_model(model, "robot/")
    state = StateMap.from_index(index)
    robot = build_pinocchio_model()
    data = mujoco.MjData(model)
    data.qpos[:] = qpos_hang
    mujoco.mj_forward(model, data)
    q_hang, _ = state.from_data(data)
    feedforward = _static_feedforward(robot, q_hang, robot.grasp_frames, 3)
    peak = 0.0
    for _ in range(int(round(DURATION / model.opt.timestep))):
        q, v = state.from_data(data)
        tau = index.write_ctrl(data, feedforward + KP * (q_hang[7:] - q[7:]) - KD * v[6:])
        peak = max(peak, float(np.abs(tau / index.ctrl_high).max()))
        mujoco.mj_step(model, data)
    q, _ = state.from_data(data)
    assert np.abs(q[7:] - q_hang[7:]).max() < 0.05
    assert abs(q[2] - q_hang[2]) < 0.02  # still hanging, not dropped
    assert data.ncon == 0  # feet clear of the floor
    assert peak < 0.5  # at most half of any joint's torque limit
