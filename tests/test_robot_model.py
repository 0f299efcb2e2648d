"""models/humanoid.xml and wbl_mujoco.robot: model facts, names, index and path handling."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbl_mujoco.exceptions import WblError
from wbl_mujoco.robot import (
    ACTUATOR_NAMES,
    CORNER_GEOMS,
    FOOT_BODIES,
    GRASP_SITES,
    HAND_BODIES,
    HUMANOID_XML,
    JOINT_NAMES,
    NQ,
    NV,
    SOLE_SITES,
    RobotIndex,
    build_pinocchio_model,
    copy_options,
    flat_ground_model,
    humanoid_xml,
)
from wbl_mujoco.robot.model import CORNER_RADIUS, FOOT_LENGTH, FOOT_WIDTH, MODELS_DIR_ENV

# Torque limits the design asks for [N m], by joint-name suffix.
TORQUE_LIMITS = {
    "hip_yaw": (200, 300),
    "hip_roll": (200, 300),
    "hip_pitch": (250, 300),
    "knee": (250, 300),
    "ankle_pitch": (100, 150),
    "ankle_roll": (100, 150),
    "waist_yaw": (100, 150),
    "waist_pitch": (100, 150),
    "shoulder_pitch": (80, 120),
    "shoulder_roll": (80, 120),
    "shoulder_yaw": (80, 120),
    "elbow": (50, 70),
}


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(HUMANOID_XML))


@pytest.fixture(scope="module")
def scene() -> mujoco.MjModel:
    return flat_ground_model("robot/")


@pytest.fixture(scope="module")
def index(scene: mujoco.MjModel) -> RobotIndex:
    return RobotIndex.from_model(scene, "robot/")


def _limit_for(name: str) -> tuple[int, int]:
    for suffix, lim in TORQUE_LIMITS.items():
        if name.endswith(suffix):
            return lim
    raise AssertionError(f"no torque limit rule for {name}")


def _home(model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return data


def test_file_is_parsable_by_pinocchio_rules() -> None:
    root = ET.parse(HUMANOID_XML).getroot()
    assert root.find(".//include") is None
    worldbody = root.find("worldbody")
    assert worldbody is not None
    bodies = worldbody.findall("body")
    assert [b.get("name") for b in bodies] == ["pelvis"]
    assert bodies[0].find("freejoint").get("name") == "root"
    # every body carries an explicit inertial, so MuJoCo and Pinocchio agree without geom inertia
    for body in root.iter("body"):
        assert body.find("inertial") is not None, body.get("name")
    option = root.find("option")
    assert option.get("integrator") == "implicitfast" and option.get("cone") == "elliptic"


def test_sizes_and_options(model: mujoco.MjModel) -> None:
    assert (model.nq, model.nv, model.nu) == (NQ, NV, len(JOINT_NAMES))
    assert model.opt.timestep == pytest.approx(0.001)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.impratio == pytest.approx(10.0)


def test_mass_height_and_com(model: mujoco.MjModel) -> None:
    mass = model.body_subtreemass[model.body("pelvis").id]
    assert 45.0 <= mass <= 75.0
    # straight legs (qpos0) with the soles on z = 0: highest geom point is the top of the head
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_kinematics(model, data)
    data.qpos[2] -= data.site_xpos[model.site("left_sole").id][2]
    mujoco.mj_kinematics(model, data)
    top = max(data.geom_xpos[g][2] + model.geom_rbound[g] for g in range(model.ngeom))
    assert 1.5 <= top <= 1.8
    home = _home(model)
    assert 0.85 <= home.subtree_com[model.body("pelvis").id][2] <= 0.95


def _joints_between(model: mujoco.MjModel, body: str, ancestor: str) -> list[str]:
    names = []
    b = model.body(body).id
    stop = model.body(ancestor).id
    while b != stop:
        for j in range(model.body_jntnum[b]):
            names.append(model.joint(model.body_jntadr[b] + j).name)
        b = model.body_parentid[b]
        assert b != 0, f"{ancestor} is not an ancestor of {body}"
    return names[::-1]


def test_kinematic_chains(model: mujoco.MjModel) -> None:
    for side, foot in zip(("left", "right"), FOOT_BODIES, strict=True):
        chain = _joints_between(model, foot, "pelvis")
        assert len(chain) == 6 and all(n.startswith(side) for n in chain)
    for side, hand in zip(("left", "right"), HAND_BODIES, strict=True):
        chain = _joints_between(model, hand, "torso")
        assert len(chain) >= 4 and all(n.startswith(side) for n in chain)
    assert _joints_between(model, "torso", "pelvis") == ["waist_yaw", "waist_pitch"]
    for name in JOINT_NAMES:
        j = model.joint(name)
        assert j.type[0] == mujoco.mjtJoint.mjJNT_HINGE and j.limited[0]
        assert j.range[0] < j.range[1]
        assert 0.01 <= model.dof_armature[j.dofadr[0]] <= 0.1
        assert 0.1 <= model.dof_damping[j.dofadr[0]] <= 1.0


def test_actuators(model: mujoco.MjModel) -> None:
    assert tuple(model.actuator(i).name for i in range(model.nu)) == ACTUATOR_NAMES
    for name in ACTUATOR_NAMES:
        act = model.actuator(name)
        jnt = model.joint(name)
        assert act.trnid[0] == jnt.id and act.gear[0] == 1.0 and act.ctrllimited[0]
        lo, hi = act.ctrlrange
        assert lo == -hi
        low, high = _limit_for(name)
        assert low <= hi <= high, name
        assert model.jnt_actfrclimited[jnt.id]
        assert tuple(model.jnt_actfrcrange[jnt.id]) == (lo, hi)


def test_feet_corners_and_sites(model: mujoco.MjModel) -> None:
    data = _home(model)
    for side in range(2):
        foot = model.body(FOOT_BODIES[side]).id
        sole = model.site(SOLE_SITES[side])
        assert sole.bodyid[0] == foot
        corners = [model.geom(n) for n in CORNER_GEOMS[side]]
        assert len(corners) == 4
        local = np.array([c.pos for c in corners])
        assert all(
            c.bodyid[0] == foot and c.type[0] == mujoco.mjtGeom.mjGEOM_SPHERE for c in corners
        )
        assert np.allclose([c.size[0] for c in corners], CORNER_RADIUS)
        # lowest points of the corner spheres lie on the sole plane, centred on the sole site
        assert np.allclose(local[:, 2] - CORNER_RADIUS, sole.pos[2])
        assert np.allclose(local[:, :2].mean(axis=0), sole.pos[:2])
        length = np.ptp(local[:, 0]) + 2 * CORNER_RADIUS
        width = np.ptp(local[:, 1]) + 2 * CORNER_RADIUS
        assert 0.22 <= length <= 0.25 and 0.10 <= width <= 0.12
        assert (length, width) == pytest.approx((FOOT_LENGTH, FOOT_WIDTH))
        for c in corners:
            assert c.priority[0] > 0 and c.solref[0] < 0.02 and c.friction[0] == pytest.approx(1.0)
        # home: corners exactly on the ground, soles flat
        bottoms = data.geom_xpos[[c.id for c in corners], 2] - CORNER_RADIUS
        assert np.all(np.abs(bottoms) < 1e-6)
        assert abs(data.site_xpos[sole.id][2]) < 1e-6
        assert data.site_xmat[sole.id].reshape(3, 3)[2, 2] == pytest.approx(1.0)
        # the foot box is above the sole: only the corners touch flat ground
        box = model.geom(FOOT_BODIES[side])
        assert data.geom_xpos[box.id][2] - box.size[2] > 1e-3
    for side in range(2):
        grasp = model.site(GRASP_SITES[side])
        assert grasp.bodyid[0] == model.body(HAND_BODIES[side]).id


def test_home_keyframe(model: mujoco.MjModel) -> None:
    data = _home(model)
    for side in ("left", "right"):
        assert 0.3 <= data.qpos[model.joint(f"{side}_knee").qposadr[0]] <= 0.5
        # arms relaxed down: hands below the shoulders and near the hips
        hand = data.site_xpos[model.site(f"{side}_grasp").id]
        shoulder = data.xpos[model.body(f"{side}_shoulder_link").id]
        assert hand[2] < shoulder[2] - 0.4
    pelvis_rot = data.xmat[model.body("pelvis").id].reshape(3, 3)
    assert np.allclose(pelvis_rot, np.eye(3))
    com = data.subtree_com[model.body("pelvis").id]
    soles = data.site_xpos[[model.site(n).id for n in SOLE_SITES]]
    # CoM above the support polygon (between the feet, inside the foot length)
    assert soles[1, 1] < com[1] < soles[0, 1]
    assert abs(com[0] - soles[:, 0].mean()) < FOOT_LENGTH / 2 - 0.03


def test_reach_with_arms_up(model: mujoco.MjModel) -> None:
    data = _home(model)
    for side in ("left", "right"):
        data.qpos[model.joint(f"{side}_shoulder_pitch").qposadr[0]] = -np.pi
        data.qpos[model.joint(f"{side}_shoulder_roll").qposadr[0]] = 0.0
        data.qpos[model.joint(f"{side}_elbow").qposadr[0]] = 0.0
    mujoco.mj_kinematics(model, data)
    for side in ("left", "right"):
        assert 2.0 <= data.site_xpos[model.site(f"{side}_grasp").id][2] <= 2.1


def _collides(model: mujoco.MjModel, a: str, b: str) -> bool:
    ga, gb = model.geom(a), model.geom(b)
    return bool((ga.contype[0] & gb.conaffinity[0]) or (gb.contype[0] & ga.conaffinity[0]))


def test_collision_filter(scene: mujoco.MjModel) -> None:
    r = "robot/"
    assert _collides(scene, r + "left_thigh", r + "right_thigh")
    assert _collides(scene, r + "left_foot", r + "right_shank")
    assert not _collides(scene, r + "left_thigh", r + "pelvis")
    assert not _collides(scene, r + "left_hand", r + "torso")
    for geom in ("left_hand", "right_hand", "left_foot_c0", "torso", "head", "pelvis"):
        assert _collides(scene, r + geom, "floor")


def _contact_pairs(model: mujoco.MjModel, data: mujoco.MjData) -> set[frozenset[str]]:
    return {
        frozenset((model.geom(c.geom[0]).name, model.geom(c.geom[1]).name))
        for c in data.contact[: data.ncon]
    }


def test_hand_and_legs_touch_in_simulation(scene: mujoco.MjModel, index: RobotIndex) -> None:
    data = mujoco.MjData(scene)
    mujoco.mj_resetDataKeyframe(scene, data, index.home_key)
    j = {n: i for i, n in enumerate(JOINT_NAMES)}
    data.qpos[index.joint_qpos[j["left_hip_roll"]]] = -0.45  # swing the left leg inward
    mujoco.mj_forward(scene, data)
    pairs = _contact_pairs(scene, data)
    assert frozenset(("robot/left_thigh", "robot/right_thigh")) in pairs
    assert not any("robot/pelvis" in p for p in pairs)
    # lower the whole robot until the left hand reaches into the floor
    hand = scene.geom("robot/left_hand").id
    data.qpos[index.qpos_adr + 2] -= data.geom_xpos[hand][2] - 0.05
    mujoco.mj_forward(scene, data)
    assert frozenset(("robot/left_hand", "floor")) in _contact_pairs(scene, data)


def test_robot_index_prefixes(index: RobotIndex) -> None:
    plain = RobotIndex.from_model(flat_ground_model(""), "")
    for field in ("joint_qpos", "joint_dofs", "ctrl_low", "ctrl_high", "corner_geoms"):
        a, b = getattr(index, field), getattr(plain, field)
        assert a.shape == b.shape and not a.flags.writeable
    assert np.array_equal(index.ctrl_high, plain.ctrl_high)
    assert index.home_key >= 0 and plain.home_key >= 0
    assert index.corner_geoms.shape == (2, 4)
    with pytest.raises(ValueError):
        index.joint_qpos[0] = 3
    home = index.home_qpos(flat_ground_model("robot/"))
    assert home.shape == (NQ,) and home[2] == pytest.approx(0.91405326)


def test_robot_index_missing_prefix(scene: mujoco.MjModel) -> None:
    with pytest.raises(
        WblError, match=r"no body 'bot/pelvis' \(robot prefix 'bot/'\).*robot/pelvis"
    ):
        RobotIndex.from_model(scene, "bot/")


def test_robot_index_offset_and_ctrl() -> None:
    spec = mujoco.MjSpec()
    box = spec.worldbody.add_body(name="box", pos=[3, 0, 0.5])
    box.add_freejoint(name="box_free")
    box.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.1])
    spec.worldbody.add_body(name="pendulum").add_joint(
        name="swing", type=mujoco.mjtJoint.mjJNT_HINGE
    )
    spec.body("pendulum").add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1], pos=[0, 0, -1])
    spec.add_actuator(name="swing_motor", target="swing", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    robot = mujoco.MjSpec.from_file(str(HUMANOID_XML))
    copy_options(robot, spec)
    spec.attach(robot, prefix="robot/", frame=spec.worldbody.add_frame())
    model = spec.compile()
    idx = RobotIndex.from_model(model, "robot/")
    assert (idx.qpos_adr, idx.qvel_adr) == (8, 7)
    assert tuple(model.joint(int(j)).name for j in idx.joint_ids) == tuple(
        "robot/" + n for n in JOINT_NAMES
    )
    data = mujoco.MjData(model)
    tau = np.linspace(-1000, 1000, len(JOINT_NAMES))
    written = idx.write_ctrl(data, tau)
    assert np.all(written <= idx.ctrl_high) and np.all(written >= idx.ctrl_low)
    assert data.ctrl[model.actuator("swing_motor").id] == 0.0
    assert np.array_equal(data.ctrl[idx.actuator_ids], written)
    with pytest.raises(WblError, match="torque vector has shape"):
        idx.write_ctrl(data, np.zeros(3))
    keyless = mujoco.MjSpec.from_file(str(HUMANOID_XML))
    keyless.delete(keyless.key("home"))
    bare = RobotIndex.from_model(keyless.compile(), "")
    assert bare.home_key == -1
    with pytest.raises(WblError, match="scene model has no keyframe 'home'"):
        bare.home_qpos(keyless.compile())


def test_models_dir_override(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    assert humanoid_xml() == HUMANOID_XML
    monkeypatch.setenv(MODELS_DIR_ENV, str(tmp_path))
    with pytest.raises(WblError, match="humanoid model not found"):
        humanoid_xml()
    (tmp_path / "humanoid.xml").write_text(HUMANOID_XML.read_text())
    assert humanoid_xml() == tmp_path / "humanoid.xml"


def test_pinocchio_model_layout(tmp_path: Path) -> None:
    robot = build_pinocchio_model()
    assert tuple(robot.model.names[2:]) == JOINT_NAMES
    assert robot.model.names[1] == "root"
    names = [robot.model.frames[f].name for f in robot.sole_frames + robot.grasp_frames]
    assert names == list(SOLE_SITES + GRASP_SITES)
    with pytest.raises(WblError, match="frame 'nose' not in the Pinocchio model"):
        robot.frame_id("nose")
    with pytest.raises(WblError, match="MJCF file not found"):
        build_pinocchio_model(tmp_path / "missing.xml")
    swapped = HUMANOID_XML.read_text().replace('name="left_knee"', 'name="left_knee_x"', 1)
    bad = tmp_path / "bad.xml"
    bad.write_text(swapped)
    with pytest.raises(WblError, match="differ from the expected"):
        build_pinocchio_model(bad)
